add_executable(cavity cavity.cpp)
target_link_libraries(cavity PRIVATE lbdem::lbdem lbdem_project_options)
# The Ghia et al. (1982) tables the driver compares with (override with --ghia-dir).
target_compile_definitions(cavity PRIVATE LBDEM_GHIA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
