# Coarse-graining tests: geometry, numbers/fits/averaging, fields on known configurations, io.
lbdem_add_test(cg_tests SOURCES test_geometry.cpp test_numbers.cpp test_fields.cpp)
