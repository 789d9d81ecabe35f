# Smoke tests of the main job's driver: a short run writes its outputs; bad flags fail clearly.
if(NOT LBDEM_BUILD_EXAMPLES)
  return()
endif()
set(_out ${CMAKE_CURRENT_BINARY_DIR}/collapse_smoke)
add_test(NAME examples.collapse.short_run
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:collapse> -DOUT=${_out}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/collapse_smoke.cmake)
add_test(NAME examples.collapse.unknown_flag COMMAND collapse --no-such-flag 1)
add_test(NAME examples.collapse.bad_value COMMAND collapse --cells-per-diameter 1)
set_tests_properties(examples.collapse.unknown_flag PROPERTIES WILL_FAIL TRUE LABELS unit)
set_tests_properties(examples.collapse.bad_value PROPERTIES
  PASS_REGULAR_EXPRESSION "--cells-per-diameter = 1 must be >= 2" LABELS unit)
set_tests_properties(examples.collapse.short_run PROPERTIES LABELS unit TIMEOUT 300)
