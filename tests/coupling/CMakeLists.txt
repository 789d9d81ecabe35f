lbdem_add_test(coupling_tests SOURCES test_coverage.cpp test_coverage_map.cpp test_psm.cpp test_psm_coupling.cpp)
