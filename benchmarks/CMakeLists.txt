# Each subdirectory with a CMakeLists.txt is one benchmark.
find_package(benchmark REQUIRED)

# lbdem_add_benchmark(<name> <sources...>)
function(lbdem_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lbdem::lbdem lbdem_project_options benchmark::benchmark)
endfunction()

file(GLOB _dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _dirs)
foreach(dir ${_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
