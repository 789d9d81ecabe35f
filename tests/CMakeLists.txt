# Tests: one GoogleTest executable per module directory (each test file covers one header).
# Fast unit and physics tests run in CI; long validations carry the ctest label `validation`
# and run with `ctest -L validation`.
find_package(GTest REQUIRED)
include(GoogleTest)

# lbdem_add_test(<name> SOURCES <files...> [LABELS <labels...>])
# Builds one test executable and registers each of its GoogleTest cases with ctest; one labelled
# validation only with LBDEM_BUILD_VALIDATION (the sanitizer pass of tools/test.sh leaves them out).
function(lbdem_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS" ${ARGN})
  if("validation" IN_LIST ARG_LABELS AND NOT LBDEM_BUILD_VALIDATION)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE lbdem::lbdem lbdem_project_options GTest::gtest_main)
  # Inputs come from the source tree; whatever a test writes goes to its build folder
  # (LBDEM_TEST_OUTPUT_DIR) or a scratch folder, never to the source tree.
  target_compile_definitions(${name} PRIVATE
    LBDEM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    LBDEM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 120)
endfunction()

# lbdem_add_compile_fail_test(<name> SOURCE <file> EXPECT <regex>)
# A misuse that must not compile: the test passes when compiling <file> (syntax only, with lbdem's
# and Eigen's include paths) fails and the compiler's output matches <regex>, the text a user
# sees (a concept's name, a static_assert's message). It fails if the file compiles, or fails to
# compile for another reason.
get_target_property(_lbdem_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
function(lbdem_add_compile_fail_test name)
  cmake_parse_arguments(ARG "" "SOURCE;EXPECT" "" ${ARGN})
  if(NOT IS_ABSOLUTE "${ARG_SOURCE}")
    set(ARG_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_SOURCE})
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMPILE=${CMAKE_CXX_COMPILER};-std=c++20;-fsyntax-only;-I${PROJECT_SOURCE_DIR}/include;-isystem;${_lbdem_eigen_inc};${ARG_SOURCE}"
            "-DEXPECT=${ARG_EXPECT}" -P ${PROJECT_SOURCE_DIR}/tests/compile_fail.cmake)
  set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()

# Module directories: each adds its own executables with lbdem_add_test.
file(GLOB _lbdem_test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _lbdem_test_dirs)
foreach(dir ${_lbdem_test_dirs})
  if(NOT dir STREQUAL "consumer" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The consumer project: built against an installed tree (find_package) and through
# add_subdirectory, as a user's project would.
set(_consumer_src ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set(_consumer_bin ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME consumer.install
  COMMAND ${CMAKE_COMMAND}
    -DLBDEM_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${_consumer_bin}/install
    -DMODE=install -DCXX=${CMAKE_CXX_COMPILER} -P ${_consumer_src}/run_consumer.cmake)
add_test(NAME consumer.add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DLBDEM_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${_consumer_bin}/subdir
    -DMODE=subdirectory -DCXX=${CMAKE_CXX_COMPILER} -P ${_consumer_src}/run_consumer.cmake)
set_tests_properties(consumer.install consumer.add_subdirectory PROPERTIES LABELS "unit;packaging")
