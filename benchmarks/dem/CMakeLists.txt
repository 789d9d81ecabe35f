lbdem_add_benchmark(bench_dem bench_dem.cpp)
