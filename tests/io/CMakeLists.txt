lbdem_add_test(io_tests SOURCES test_cli.cpp test_csv.cpp test_json.cpp test_vtk.cpp test_umbrella.cpp test_checkpoint.cpp test_progress.cpp)
