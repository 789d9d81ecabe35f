lbdem_add_test(io_tests SOURCES test_cli.cpp test_csv.cpp test_json.cpp test_vtk.cpp
  test_umbrella.cpp test_checkpoint.cpp test_progress.cpp)

# Compile-fail tests: a misuse must be rejected by the concept, and the compiler's message must
# name it (PASS_REGULAR_EXPRESSION), so that users see which requirement they broke.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(_case IN ITEMS "cli_unsupported_type;CliValue" "vtk_unsupported_type;VtkScalar")
  list(GET _case 0 _file)
  list(GET _case 1 _concept)
  add_test(NAME io.compile_fail.${_file}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
      -I${_eigen_inc} ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${_file}.cpp)
  set_tests_properties(io.compile_fail.${_file} PROPERTIES
    PASS_REGULAR_EXPRESSION "${_concept}" LABELS unit)
endforeach()
