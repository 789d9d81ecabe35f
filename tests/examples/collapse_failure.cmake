# A collapse that diverges stops with exit code 3, the step, time, place and cause, keeps its
# last checkpoint and writes the state it stopped in to failure.ckp.
# -DEXE=... -DOUT=... -DARGS="..." -DEVERY=<checkpoint interval, s>
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} ${ARGS} --checkpoint-every ${EVERY} --vtk-every 0 --cg-every 0
                        --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "expected exit code 3 (unstable run), got ${rc}: ${err}")
endif()
foreach(text "the run stopped at step [0-9]+ \\(t = [0-9.e-]+ s\\)" "run stopped at step [0-9]+, "
             "the state at the failure is in .*failure.ckp" "the last good state is in .*checkpoint.ckp")
  if(NOT err MATCHES "${text}")
    message(FATAL_ERROR "stderr does not say '${text}': ${err}")
  endif()
endforeach()
foreach(f checkpoint.ckp failure.ckp summary.json)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "${OUT}/${f} was not written")
  endif()
endforeach()
file(READ ${OUT}/summary.json s)
string(JSON done GET "${s}" completed)
string(JSON last GET "${s}" last_checkpoint)
if(done OR NOT last MATCHES "checkpoint.ckp$")
  message(FATAL_ERROR "summary.json: completed ${done}, last_checkpoint ${last}")
endif()
message(STATUS "${err}")
