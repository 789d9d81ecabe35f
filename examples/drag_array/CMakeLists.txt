# drag_array: Stokes drag on a sphere in a periodic simple cubic array against Zick & Homsy 1982.
add_executable(drag_array main.cpp)
target_link_libraries(drag_array PRIVATE lbdem::lbdem lbdem_project_options)
