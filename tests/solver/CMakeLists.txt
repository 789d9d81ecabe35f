lbdem_add_test(solver_tests SOURCES test_solver.cpp test_paper_model.cpp test_bounce_back_regime.cpp)
# 1 vs 2 threads bit for bit: not under AddressSanitizer (it checks memory, not the bits; tools/
# test.sh), under ThreadSanitizer yes.
if(NOT LBDEM_SANITIZE MATCHES "address")
  lbdem_add_test(solver_thread_tests SOURCES test_thread_determinism.cpp)
endif()
lbdem_add_test(solver_checkpoint_tests SOURCES test_checkpoint_restart.cpp)
lbdem_add_test(solver_validation SOURCES validation_solver.cpp LABELS validation)
lbdem_add_test(solver_output_tests SOURCES test_output.cpp)

# Writes the output of solver/output.hpp with expected values for tests/io/check_with_vtk.py
# (ctest io.vtk_samples.read_with_vtk, in tests/io).
add_executable(solver_output_samples output_samples.cpp)
target_link_libraries(solver_output_samples PRIVATE lbdem::lbdem lbdem_project_options)
add_test(NAME solver.output_samples.write
  COMMAND solver_output_samples ${PROJECT_BINARY_DIR}/vtk_samples/solver)
set_tests_properties(solver.output_samples.write PROPERTIES
  FIXTURES_SETUP solver_output_samples LABELS unit)
