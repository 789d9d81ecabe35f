lbdem_add_test(lbm_tests SOURCES test_collision.cpp test_poiseuille.cpp test_fluid.cpp
               test_cavity.cpp test_taylor_green.cpp test_monitor.cpp)
# Full-size runs: ctest -L validation (minutes).
lbdem_add_test(lbm_validation SOURCES test_validation.cpp LABELS validation)
