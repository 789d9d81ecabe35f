lbdem_add_test(solver_tests SOURCES test_solver.cpp)
lbdem_add_test(solver_validation SOURCES validation_solver.cpp LABELS validation)
# clang: the fluid-only model's Fluid lives inside the Solver object, and clang then cannot prove
# that the fluid's own members (forcing, collision) do not alias the population stores, so the
# `omp simd` sweep in lbm/fluid.hpp reports -Wpass-failed. The fix belongs in fluid.hpp (copy
# the policies to locals before the loop); reported to the lead.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(solver_tests PRIVATE -Wno-pass-failed)
endif()
