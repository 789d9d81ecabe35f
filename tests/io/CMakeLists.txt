lbdem_add_test(io_tests SOURCES test_cli.cpp test_csv.cpp test_json.cpp test_vtk.cpp
  test_umbrella.cpp test_checkpoint.cpp test_progress.cpp test_csv_reader.cpp)

# Compile-fail tests: a misuse must be rejected by the concept, and the compiler's message must
# name it, so that users see which requirement they broke.
lbdem_add_compile_fail_test(io.compile_fail.cli_unsupported_type
  SOURCE compile_fail/cli_unsupported_type.cpp EXPECT "CliValue")
lbdem_add_compile_fail_test(io.compile_fail.vtk_unsupported_type
  SOURCE compile_fail/vtk_unsupported_type.cpp EXPECT "VtkScalar")

# Load sample files with VTK's own readers (Debian's python3-vtk9, run by /usr/bin/python3):
# io_vtk_samples writes every format, solver_output_samples (tests/solver) the library writers'
# files with their expected values. Without python3-vtk9 the check exits 77 and ctest reports it
# as skipped, with the reason in its output (apt-get install -y python3-vtk9; tools/deps.sh).
add_executable(io_vtk_samples vtk_samples.cpp)
target_link_libraries(io_vtk_samples PRIVATE lbdem::lbdem lbdem_project_options)
set(_samples ${PROJECT_BINARY_DIR}/vtk_samples)
add_test(NAME io.vtk_samples.write COMMAND io_vtk_samples ${_samples}/io)
set_tests_properties(io.vtk_samples.write PROPERTIES FIXTURES_SETUP io_vtk_samples LABELS unit)
find_program(LBDEM_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LBDEM_SYSTEM_PYTHON3)
  add_test(NAME io.vtk_samples.read_with_vtk
    COMMAND ${LBDEM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_with_vtk.py
      ${_samples}/io ${_samples}/solver)
else()
  add_test(NAME io.vtk_samples.read_with_vtk
    COMMAND sh -c "echo 'SKIP: /usr/bin/python3 not found: install python3-vtk9'; exit 77")
endif()
set_tests_properties(io.vtk_samples.read_with_vtk PROPERTIES
  FIXTURES_REQUIRED "io_vtk_samples;solver_output_samples" SKIP_RETURN_CODE 77 LABELS unit)
