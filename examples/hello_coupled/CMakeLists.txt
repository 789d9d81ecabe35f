add_executable(hello_coupled main.cpp)
target_link_libraries(hello_coupled PRIVATE lbdem::lbdem lbdem_project_options)
