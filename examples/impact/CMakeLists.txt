add_executable(impact main.cpp)
target_link_libraries(impact PRIVATE lbdem::lbdem lbdem_project_options)
