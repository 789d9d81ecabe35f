lbdem_add_test(core_tests SOURCES test_error.cpp test_parallel.cpp)
