lbdem_add_test(solver_tests SOURCES test_solver.cpp)
lbdem_add_test(solver_validation SOURCES validation_solver.cpp LABELS validation)
# clang 14 reports -Wpass-failed ("loop not vectorized") for the `omp simd` sweep of
# lbm/fluid.hpp in the hook-free fluid this test instantiates (as it does for a plain
# Fluid<D3Q19, double, BGK, AA> in benchmarks/coupling). The fix belongs in lbm/fluid.hpp;
# reported to the lead. Only the diagnostic is relaxed, for this target.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(solver_tests PRIVATE -Wno-pass-failed)
endif()
