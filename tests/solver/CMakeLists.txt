lbdem_add_test(solver_tests SOURCES test_solver.cpp)
