# Coarse-graining tests: geometry, numbers/fits/averaging, fields on known configurations, io and
# (when the examples are built) the lbdem-cg tool end to end.
lbdem_add_test(cg_tests SOURCES test_geometry.cpp test_numbers.cpp test_fields.cpp test_io.cpp)
if(LBDEM_BUILD_EXAMPLES)
  target_compile_definitions(cg_tests PRIVATE LBDEM_CG_TOOL="$<TARGET_FILE:lbdem-cg>")
  add_dependencies(cg_tests lbdem-cg)
endif()
