# cmake "-DCOMPILE=<compiler;args...;file>" -DEXPECT=<regex> -P compile_fail.cmake
# Passes when the compilation fails and its output matches EXPECT (lbdem_add_compile_fail_test).
execute_process(COMMAND ${COMPILE} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "compiled, but must not:\n${COMPILE}")
endif()
if(NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "failed to compile, but without the expected message '${EXPECT}':\n${out}")
endif()
message(STATUS "rejected with '${EXPECT}'")
