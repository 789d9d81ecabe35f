# Coarse-graining tests: geometry, numbers/fits/averaging, fields on known configurations, io and
# (when the examples are built) the lbdem-cg tool end to end.
lbdem_add_test(cg_tests SOURCES test_geometry.cpp test_numbers.cpp test_fields.cpp test_io.cpp
  test_lees_edwards.cpp test_study.cpp)
# A pile settled by lbdem::dem, coarse-grained through the solver's views of dem's arrays
# (solver/cg_views.hpp; integration checks: the cg module itself needs core only).
lbdem_add_test(cg_dem_tests SOURCES test_dem_pile.cpp test_cg_views.cpp test_cg_recorder.cpp)
if(TARGET lbdem-cg)
  foreach(_t cg_tests cg_dem_tests)
    target_compile_definitions(${_t} PRIVATE LBDEM_CG_TOOL="$<TARGET_FILE:lbdem-cg>")
    add_dependencies(${_t} lbdem-cg)
  endforeach()
endif()

# Compile-fail checks: a wrong policy must stop compilation with the readable static_assert text.
lbdem_add_compile_fail_test(cg.compile_fail.wrong_dimension SOURCE compile_fail/wrong_dimension.cpp
  EXPECT "the coordinates policy is for another dimension")
lbdem_add_compile_fail_test(cg.compile_fail.not_a_kernel SOURCE compile_fail/not_a_kernel.cpp
  EXPECT "Kernel must provide name, validate")
