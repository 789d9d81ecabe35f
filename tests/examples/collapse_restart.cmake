# A collapse killed with SIGKILL after its checkpoint and restarted from it ends exactly as the
# same run uninterrupted: front.csv, limiter.csv, the .pvd series, the coarse graining's files and
# the snapshots (with --cg-every and --snapshot-every in ARGS) byte for byte, the summary's
# numbers equal.
# Then a restart with a changed physics flag is refused, naming the flag and both values.
# -DEXE=... -DOUT=... -DARGS="--scheme;paper;..." -DEVERY=<checkpoint interval, s>
file(REMOVE_RECURSE ${OUT})
set(a ${OUT}/straight)
set(b ${OUT}/killed)
execute_process(COMMAND ${EXE} ${ARGS} --checkpoint-every ${EVERY} --out ${a}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the uninterrupted run exited with ${rc}")
endif()

# The same run in the background, killed with SIGKILL once its first checkpoint exists.
list(JOIN ARGS " " args)
execute_process(COMMAND bash -c "
  ${EXE} ${args} --checkpoint-every ${EVERY} --out ${b} > ${OUT}/killed.log 2>&1 &
  pid=$!
  while [ ! -f ${b}/checkpoint.ckp ]; do
    kill -0 $pid 2>/dev/null || { echo 'the run ended before its checkpoint'; exit 3; }
    sleep 0.02
  done
  kill -9 $pid
  wait $pid
  [ -f ${b}/summary.json ] && { echo 'the run completed before it was killed'; exit 4; }
  exit 0"
  RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "killing the run failed (${rc}): ${log}")
endif()

execute_process(COMMAND ${EXE} ${ARGS} --checkpoint-every ${EVERY} --out ${b}
                        --restart ${b}/checkpoint.ckp
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the restarted run exited with ${rc}: ${out} ${err}")
endif()
if(NOT out MATCHES "restarting from .* at step [1-9]")
  message(FATAL_ERROR "the restarted run did not restart: ${out}")
endif()

file(GLOB probes RELATIVE ${a} ${a}/cg/probe_*.csv)
file(GLOB snapshots RELATIVE ${a} ${a}/snapshots/*.csv)
foreach(f front.csv limiter.csv particles.pvd fluid.pvd cg/fields.cgs cg/fields.pvd
          cg/stages.csv cg/recorder.json ${probes} ${snapshots})
  if(EXISTS ${a}/${f})
    file(READ ${a}/${f} x)
    file(READ ${b}/${f} y)
    if(NOT x STREQUAL y)
      message(FATAL_ERROR "${f} of the restarted run differs from the uninterrupted run's")
    endif()
  endif()
endforeach()
file(READ ${a}/summary.json sa)
file(READ ${b}/summary.json sb)
foreach(key completed steps final_front final_height runout height_ratio final_solid_fraction
            initial_solid_fraction)
  string(JSON x GET "${sa}" ${key})
  string(JSON y GET "${sb}" ${key})
  if(NOT x STREQUAL y)
    message(FATAL_ERROR "summary ${key}: uninterrupted ${x}, restarted ${y}")
  endif()
endforeach()
string(JSON has_limiter ERROR_VARIABLE none GET "${sa}" limiter)
if(NOT none)
  foreach(key limited_cell_steps max_limited_cells_in_a_step momentum_lost_Ns)
    string(JSON x GET "${sa}" limiter ${key})
    string(JSON y GET "${sb}" limiter ${key})
    if(NOT x STREQUAL y)
      message(FATAL_ERROR "summary limiter ${key}: uninterrupted ${x}, restarted ${y}")
    endif()
  endforeach()
endif()
string(JSON front GET "${sb}" final_front)
message(STATUS "restarted run ends as the uninterrupted one: L_f = ${front} m")

# A changed physics flag is refused before anything is loaded.
execute_process(COMMAND ${EXE} ${ARGS} --viscosity 0.04 --out ${OUT}/changed
                        --restart ${b}/checkpoint.ckp
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--viscosity differs: the checkpoint has 0.05, this run 0.04")
  message(FATAL_ERROR "a restart with another --viscosity was not refused (${rc}): ${err}")
endif()
