lbdem_add_test(units_tests SOURCES test_converter.cpp test_dem_step.cpp test_guard.cpp)
