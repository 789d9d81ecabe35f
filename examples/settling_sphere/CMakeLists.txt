# settling_sphere: a sphere settling in a closed box after ten Cate et al. 2002 (cases E1-E4).
add_executable(settling_sphere main.cpp)
target_link_libraries(settling_sphere PRIVATE lbdem::lbdem lbdem_project_options)
