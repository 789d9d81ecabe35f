# A user's project: consumes lbdem either through find_package or through add_subdirectory.
cmake_minimum_required(VERSION 3.21)
project(lbdem_consumer LANGUAGES CXX)
if(LBDEM_SUBDIRECTORY)
  add_subdirectory(${LBDEM_SUBDIRECTORY} lbdem)
else()
  find_package(lbdem 0.1 REQUIRED)
endif()
add_executable(consumer main.cpp)
# lbdem::no_math_errno: the opt-in -fno-math-errno (vectorized std::sqrt), exported with lbdem.
target_link_libraries(consumer PRIVATE lbdem::lbdem lbdem::no_math_errno)
