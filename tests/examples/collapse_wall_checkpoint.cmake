# --checkpoint-wall alone writes checkpoints by wall time: with an interval below one step's wall
# time the run leaves a checkpoint of its last step, which a restart to the same end accepts.
# -DEXE=... -DOUT=... -DARGS="..."
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} ${ARGS} --checkpoint-wall 1e-9 --vtk-every 0 --cg-every 0
                        --out ${OUT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "collapse --checkpoint-wall exited with ${rc}: ${err}")
endif()
if(NOT EXISTS ${OUT}/checkpoint.ckp)
  message(FATAL_ERROR "--checkpoint-wall 1e-9 wrote no ${OUT}/checkpoint.ckp")
endif()
execute_process(COMMAND ${EXE} ${ARGS} --vtk-every 0 --cg-every 0 --out ${OUT}
                        --restart ${OUT}/checkpoint.ckp
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the restart from the wall-time checkpoint exited with ${rc}: ${err}")
endif()
