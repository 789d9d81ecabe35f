lbdem_add_test(lbm_tests SOURCES test_collision.cpp test_poiseuille.cpp test_fluid.cpp test_cavity.cpp)
