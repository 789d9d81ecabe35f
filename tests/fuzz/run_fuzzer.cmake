# cmake -DEXE=<harness> -DSECONDS=<s> -DSEEDS=<seed corpus> -DWORK=<scratch dir> -P run_fuzzer.cmake
# A fixed-seed libFuzzer run from the seed corpus; new inputs go to WORK/corpus, a crashing input
# to WORK/crash-* (never into the source tree). Fails when the harness does.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus)
execute_process(
  COMMAND ${EXE} -seed=1 -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048 -max_len=4096
          -print_final_stats=1 -artifact_prefix=${WORK}/ ${WORK}/corpus ${SEEDS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB crashes ${WORK}/crash-* ${WORK}/timeout-* ${WORK}/oom-* ${WORK}/leak-*)
  message(FATAL_ERROR "${EXE} failed (${rc}); input: ${crashes}")
endif()
