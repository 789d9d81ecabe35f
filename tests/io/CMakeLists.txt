lbdem_add_test(io_tests SOURCES test_cli.cpp test_csv.cpp test_json.cpp test_vtk.cpp
  test_umbrella.cpp test_checkpoint.cpp test_progress.cpp test_csv_reader.cpp)

# Compile-fail tests: a misuse must be rejected by the concept, and the compiler's message must
# name it, so that users see which requirement they broke.
lbdem_add_compile_fail_test(io.compile_fail.cli_unsupported_type
  SOURCE compile_fail/cli_unsupported_type.cpp EXPECT "CliValue")
lbdem_add_compile_fail_test(io.compile_fail.vtk_unsupported_type
  SOURCE compile_fail/vtk_unsupported_type.cpp EXPECT "VtkScalar")

# Optional: load sample files with VTK's own readers when Debian's python3-vtk9 is installed
# (`apt-get install -y python3-vtk9`). Configure-time probe; skipped silently otherwise.
add_executable(io_vtk_samples vtk_samples.cpp)
target_link_libraries(io_vtk_samples PRIVATE lbdem::lbdem lbdem_project_options)
find_program(LBDEM_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LBDEM_SYSTEM_PYTHON3)
  execute_process(COMMAND ${LBDEM_SYSTEM_PYTHON3} -c "import vtk"
    RESULT_VARIABLE _no_vtk OUTPUT_QUIET ERROR_QUIET)
  if(_no_vtk EQUAL 0)
    set(_dir ${CMAKE_CURRENT_BINARY_DIR}/vtk_samples)
    add_test(NAME io.vtk_samples.write COMMAND io_vtk_samples ${_dir})
    add_test(NAME io.vtk_samples.read_with_vtk
      COMMAND ${LBDEM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_with_vtk.py ${_dir})
    set_tests_properties(io.vtk_samples.write PROPERTIES FIXTURES_SETUP io_vtk_samples LABELS unit)
    set_tests_properties(io.vtk_samples.read_with_vtk PROPERTIES
      FIXTURES_REQUIRED io_vtk_samples LABELS unit)
  endif()
endif()
