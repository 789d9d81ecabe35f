# DEM tests. Fast suite: dem_tests (CI). Long validations: dem_validation (ctest -L validation).
lbdem_add_test(dem_tests SOURCES test_material.cpp test_system.cpp test_impact.cpp test_dynamics.cpp test_statics.cpp)
