lbdem_add_benchmark(bench_coupling bench_coupling.cpp)
# clang 14: -Wpass-failed on the `omp simd` sweep of lbm/fluid.hpp (the fluid-only reference
# kernel); see tests/solver/CMakeLists.txt. Reported to the lead.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(bench_coupling PRIVATE -Wno-pass-failed)
endif()
