lbdem_add_test(lattice_tests SOURCES test_lattice.cpp)
