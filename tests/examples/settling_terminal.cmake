# Runs settling_sphere with ARGS and checks that it completed and that its maximum settling
# velocity lies within TOL (relative) of ten Cate et al. 2002's measured maximum (Table II), and
# that the sphere reached a terminal velocity (summary.json's u_at_gap_3d_over_u_max).
# -DEXE=... -DOUT=... -DARGS="--case;E2;..." -DTOL=0.05
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} ${ARGS} --out ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "settling_sphere ${ARGS} exited with ${rc}")
endif()
file(READ ${OUT}/summary.json s)
string(JSON done GET "${s}" completed)
if(NOT done)
  message(FATAL_ERROR "settling_sphere ${ARGS} did not complete")
endif()
string(JSON err GET "${s}" u_max_error_vs_measured)
string(JSON umax GET "${s}" u_max_m_s)
string(JSON d GET "${s}" diameter_m)
message(STATUS "settling_sphere ${ARGS}: u_max ${umax} m/s, ${err} against the measured maximum")
if(err GREATER ${TOL} OR err LESS -${TOL})
  message(FATAL_ERROR "u_max is ${err} off the measured maximum (tolerance ${TOL})")
endif()
# The terminal velocity: at three diameters above the floor the sphere still moves at its maximum
# (within 2 %; the floor slows it only closer).
string(JSON plateau GET "${s}" u_at_gap_3d_over_u_max)
if(plateau LESS 0.98)
  message(FATAL_ERROR "at a gap of 3 d the sphere moves at ${plateau} of its maximum: no terminal velocity")
endif()
