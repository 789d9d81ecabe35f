cmake_minimum_required(VERSION 3.21)

# The version lives in include/lbdem/version.hpp; read it so there is one source of truth.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/lbdem/version.hpp" _lbdem_version_hpp)
string(REGEX MATCH "LBDEM_VERSION_MAJOR ([0-9]+)" _ "${_lbdem_version_hpp}")
set(_major "${CMAKE_MATCH_1}")
string(REGEX MATCH "LBDEM_VERSION_MINOR ([0-9]+)" _ "${_lbdem_version_hpp}")
set(_minor "${CMAKE_MATCH_1}")
string(REGEX MATCH "LBDEM_VERSION_PATCH ([0-9]+)" _ "${_lbdem_version_hpp}")
set(_patch "${CMAKE_MATCH_1}")

project(lbdem VERSION ${_major}.${_minor}.${_patch} LANGUAGES CXX
        DESCRIPTION "Header-only LBM-DEM library for fluid-immersed granular flow")

option(LBDEM_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(LBDEM_BUILD_VALIDATION "Build the long validations (ctest label validation) with the tests" ON)
option(LBDEM_BUILD_EXAMPLES "Build the example drivers" ${PROJECT_IS_TOP_LEVEL})
option(LBDEM_BUILD_BENCHMARKS "Build the micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(LBDEM_WERROR "Treat warnings as errors on lbdem's own targets" OFF)
option(LBDEM_NATIVE "Compile lbdem's own targets with -march=native" ${PROJECT_IS_TOP_LEVEL})
option(LBDEM_WITH_ZLIB "zlib-compressed VTK output and input (io/vtk.hpp) when zlib is found" ON)
option(LBDEM_NO_MATH_ERRNO "Compile lbdem's own targets with -fno-math-errno (lbdem::no_math_errno)" ON)
set(LBDEM_SANITIZE "" CACHE STRING
    "Sanitizers for lbdem's own targets, as -fsanitize= takes them (e.g. address,undefined; thread)")
option(LBDEM_BUILD_FUZZERS "Build the libFuzzer harnesses of the readers (clang++ only)" OFF)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# --- the library: an INTERFACE target ------------------------------------------------------------
add_library(lbdem INTERFACE)
add_library(lbdem::lbdem ALIAS lbdem)
target_compile_features(lbdem INTERFACE cxx_std_20)
target_include_directories(lbdem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lbdem INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)

# Optional zlib: VtkCompression::zlib in io/vtk.hpp and its reader. Without it the library stays
# header-only and usable; asking for compressed output is then an InputError at run time.
set(LBDEM_HAVE_ZLIB OFF)
if(LBDEM_WITH_ZLIB)
  find_package(ZLIB)
  if(ZLIB_FOUND)
    set(LBDEM_HAVE_ZLIB ON)
    target_link_libraries(lbdem INTERFACE ZLIB::ZLIB)
    target_compile_definitions(lbdem INTERFACE LBDEM_HAVE_ZLIB=1)
    message(STATUS "lbdem: zlib ${ZLIB_VERSION_STRING} found: zlib-compressed VTK enabled")
  else()
    message(WARNING "lbdem: zlib not found: zlib-compressed VTK output is disabled (Debian: "
                    "apt-get install zlib1g-dev, or configure with -DLBDEM_WITH_ZLIB=OFF to "
                    "silence this)")
  endif()
else()
  message(STATUS "lbdem: LBDEM_WITH_ZLIB=OFF: zlib-compressed VTK disabled")
endif()

# --- opt-in flags for consumers --------------------------------------------------------------------
# -fno-math-errno: with errno to set, g++ and clang keep every std::sqrt scalar, which blocks the
# vectorization of the loops that take one (the Smagorinsky collision, the edge-length coverage);
# without it they vectorize, with the same results (IEEE sqrt is correctly rounded either way).
# The main job runs 2.4-3.1x faster with it (docs/performance.md). Link lbdem::no_math_errno to opt in.
add_library(lbdem_no_math_errno INTERFACE)
add_library(lbdem::no_math_errno ALIAS lbdem_no_math_errno)
set_target_properties(lbdem_no_math_errno PROPERTIES EXPORT_NAME no_math_errno)
target_compile_options(lbdem_no_math_errno INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)

# --- warnings and flags for our own targets only (never forced on consumers) ---------------------
add_library(lbdem_project_options INTERFACE)
target_compile_options(lbdem_project_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<BOOL:${LBDEM_WERROR}>>:-Werror>
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<BOOL:${LBDEM_NATIVE}>>:-march=native>)
if(LBDEM_NO_MATH_ERRNO)
  target_link_libraries(lbdem_project_options INTERFACE lbdem_no_math_errno)
endif()
# Sanitizers: every finding stops the program (-fno-sanitize-recover), so a test that triggers one
# fails. Instrumented loops do not vectorize, so clang's "loop not vectorized" warning for the
# `omp simd` loops (-Wpass-failed) says nothing about the code there and is off.
if(LBDEM_SANITIZE)
  set(_lbdem_san -fsanitize=${LBDEM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(lbdem_project_options INTERFACE ${_lbdem_san}
    $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
  target_link_options(lbdem_project_options INTERFACE ${_lbdem_san})
endif()

# --- install + export -----------------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lbdem lbdem_no_math_errno EXPORT lbdemTargets)
install(EXPORT lbdemTargets NAMESPACE lbdem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lbdem)
configure_package_config_file(cmake/lbdemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lbdemConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lbdem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lbdemConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lbdemConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/lbdemConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lbdem)

# The examples come before the tests: tests of a driver are registered when its target exists.
if(LBDEM_BUILD_TESTS)
  enable_testing()
endif()
if(LBDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LBDEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LBDEM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
