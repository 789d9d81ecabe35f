add_executable(collapse main.cpp)
target_link_libraries(collapse PRIVATE lbdem::lbdem lbdem_project_options)
