# Each subdirectory with a CMakeLists.txt is one example.
# LBDEM_SKIP_EXAMPLES: examples not to build (a list). tools/test.sh skips drag_array and
# settling_sphere in its clang++ pass: they instantiate every scheme, weighting, collision and
# real type, and clang++ -O3 takes 17-19 min for each on two cores (g++: 4 min).
set(LBDEM_SKIP_EXAMPLES "" CACHE STRING "Examples not to build (a ;-list of directory names)")
file(GLOB _dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _dirs)
foreach(dir ${_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST LBDEM_SKIP_EXAMPLES)
    add_subdirectory(${dir})
  endif()
endforeach()
