add_executable(dry_collapse main.cpp)
target_link_libraries(dry_collapse PRIVATE lbdem::lbdem lbdem_project_options)
