lbdem_add_benchmark(lbm_bench bench_lbm.cpp)
