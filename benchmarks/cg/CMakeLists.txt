# Coarse-graining cost per particle and per contact (docs/performance-cg.md).
lbdem_add_benchmark(bench_cg bench_cg.cpp)
