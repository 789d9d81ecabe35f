# Each subdirectory with a CMakeLists.txt is one example.
# LBDEM_SKIP_EXAMPLES: examples not to build (a list). tools/test.sh's sanitizer pass builds only
# the drivers its tests run (the DEM ones and lbdem-cg); the others get clang++'s syntax check.
set(LBDEM_SKIP_EXAMPLES "" CACHE STRING "Examples not to build (a ;-list of directory names)")
file(GLOB _dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _dirs)
foreach(dir ${_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST LBDEM_SKIP_EXAMPLES)
    add_subdirectory(${dir})
  endif()
endforeach()
