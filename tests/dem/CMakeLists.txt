# DEM tests. Fast suite: dem_tests (CI). Long validations: dem_validation (ctest -L validation).
lbdem_add_test(dem_tests SOURCES test_material.cpp test_system.cpp test_impact.cpp test_dynamics.cpp
               test_statics.cpp test_lammps_laws.cpp test_slots.cpp)
lbdem_add_test(dem_checkpoint_tests SOURCES test_system_checkpoint.cpp)
lbdem_add_test(dem_validation SOURCES test_validation.cpp LABELS validation)

# Compile-fail checks: the sentence a user sees for a slot that does not meet its contract.
get_target_property(_dem_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(_dem_compile_fail
  "normal_without_force|first \\(normal\\) slot must compute the elastic force"
  "damping_without_coefficient|second \\(damping\\) slot must give the dashpot"
  "tangential_without_force|third \\(tangential\\) slot must give the force"
  "rolling_wrong_torque|fourth \\(rolling\\) slot must give the couple"
  "twisting_without_torque|fifth \\(twisting\\) slot must give the couple"
  "rolling_without_parameters|every slot must declare its parameters"
  "tsuji_with_hooke|TsujiDamping is calibrated for a Hertzian"
  "flat_material_for_own_slot|a slot of this law has no `static params<T> from")
foreach(_entry ${_dem_compile_fail})
  string(REPLACE "|" ";" _parts "${_entry}")
  list(GET _parts 0 _case)
  list(GET _parts 1 _regex)
  add_test(NAME dem.compile_fail.${_case}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
            -isystem ${_dem_eigen_inc} ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${_case}.cpp)
  set_tests_properties(dem.compile_fail.${_case} PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "${_regex}")
endforeach()

# Drivers: --help works, a bad flag is a clear error, and a tiny run completes.
if(TARGET impact AND TARGET dry_collapse AND TARGET elastic_gas)
  add_test(NAME dem.impact.help COMMAND impact --help)
  add_test(NAME dem.impact.bad_flag COMMAND impact --tset 3)
  set_tests_properties(dem.impact.bad_flag PROPERTIES PASS_REGULAR_EXPRESSION "error: .*--tset")
  add_test(NAME dem.impact.test3 COMMAND impact --test 3 --points 3 --out ${CMAKE_CURRENT_BINARY_DIR}/impact_out)
  set_tests_properties(dem.impact.test3 PROPERTIES PASS_REGULAR_EXPRESSION "max_relative_error_e")
  add_test(NAME dem.dry_collapse.help COMMAND dry_collapse --help)
  add_test(NAME dem.dry_collapse.bad_value COMMAND dry_collapse --dim 4)
  set_tests_properties(dem.dry_collapse.bad_value PROPERTIES PASS_REGULAR_EXPRESSION "--dim = 4 must be 2 or 3")
  add_test(NAME dem.dry_collapse.tiny COMMAND dry_collapse --dim 2 --length 0.015 --aspect 1
           --tank-length 0.08 --t-end 0.05 --vtk-every 0.025 --out ${CMAKE_CURRENT_BINARY_DIR}/collapse_out)
  set_tests_properties(dem.dry_collapse.tiny PROPERTIES PASS_REGULAR_EXPRESSION "run-out")
  add_test(NAME dem.elastic_gas.help COMMAND elastic_gas --help)
  add_test(NAME dem.elastic_gas.bad_value COMMAND elastic_gas --dim 1)
  set_tests_properties(dem.elastic_gas.bad_value PROPERTIES PASS_REGULAR_EXPRESSION "--dim = 1 must be 2 or 3")
  add_test(NAME dem.elastic_gas.tiny COMMAND elastic_gas --collisions 5 --samples 5
           --out ${CMAKE_CURRENT_BINARY_DIR}/elastic_gas_out)
  set_tests_properties(dem.elastic_gas.tiny PROPERTIES PASS_REGULAR_EXPRESSION "shadow_corrected_verlet [0-9]")
  set_tests_properties(dem.impact.help dem.impact.bad_flag dem.impact.test3 dem.dry_collapse.help
                       dem.dry_collapse.bad_value dem.dry_collapse.tiny dem.elastic_gas.help
                       dem.elastic_gas.bad_value dem.elastic_gas.tiny PROPERTIES LABELS unit)
endif()
