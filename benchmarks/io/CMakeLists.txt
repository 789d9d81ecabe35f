# Plain executable (no Google Benchmark): it times whole file writes, which are few and long.
add_executable(vtk_bench bench_vtk.cpp)
target_link_libraries(vtk_bench PRIVATE lbdem::lbdem lbdem_project_options)
# The same for a checkpoint of a fluid and of a DEM system (docs/performance.md).
add_executable(checkpoint_bench bench_checkpoint.cpp)
target_link_libraries(checkpoint_bench PRIVATE lbdem::lbdem lbdem_project_options)
