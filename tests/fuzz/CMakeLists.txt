# libFuzzer harnesses, one per reader a user can feed a file (or a command line), with a seed
# corpus in corpus/<harness>/. Built with -DLBDEM_BUILD_FUZZERS=ON (clang++ only); each harness
# gets a ctest `fuzz.<harness>` (label fuzz): a fixed-seed run of LBDEM_FUZZ_SECONDS seconds that
# starts from the corpus and fails on any crash, sanitizer report, uncaught exception other than
# InputError, or broken property. New inputs and crash files go to the build tree.
if(NOT LBDEM_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "LBDEM_BUILD_FUZZERS needs clang++ (libFuzzer)")
endif()
set(LBDEM_FUZZ_SECONDS 20 CACHE STRING "Length of each ctest fuzz run, in seconds")

foreach(_harness csv_table snapshot series cg_series_file vtk checkpoint json cli)
  set(_name fuzz_${_harness})
  add_executable(${_name} ${_name}.cpp)
  target_link_libraries(${_name} PRIVATE lbdem::lbdem lbdem_project_options)
  target_compile_options(${_name} PRIVATE -fsanitize=fuzzer,address,undefined
                                          -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME fuzz.${_harness}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${_name}> -DSECONDS=${LBDEM_FUZZ_SECONDS}
      -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_name} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${_name}.run
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  math(EXPR _timeout "${LBDEM_FUZZ_SECONDS} * 3 + 60")
  set_tests_properties(fuzz.${_harness} PROPERTIES LABELS fuzz TIMEOUT ${_timeout})
endforeach()
