# drag_array --packing random against van der Hoef, Beetstra & Kuipers 2005 (J. Fluid Mech.
# 528:233, eq. 42): the drag F = (1 - phi) K of a random array must lie within TOL of their fit.
# -DEXE=... -DOUT=... -DARGS="..." -DTOL=<relative>
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} ${ARGS} --packing random --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "drag_array ${ARGS} exited with ${rc} (1: not steady): ${out} ${err}")
endif()
file(READ ${OUT}/summary.json s)
string(JSON e GET "${s}" relative_error)
string(JSON F GET "${s}" F_drag)
string(JSON ref GET "${s}" F_van_der_hoef_fit)
message(STATUS "F ${F} against van der Hoef et al. ${ref}: relative error ${e}")
if(e GREATER ${TOL} OR e LESS -${TOL})
  message(FATAL_ERROR "F ${F} is off van der Hoef et al.'s ${ref} by ${e} (allowed ${TOL})")
endif()
