# Smoke tests of the main job's driver: a short run writes its outputs; bad flags fail clearly.
# The tests that run a driver's simulation also carry the label driver_run: the sanitizer build
# (tools/test.sh) leaves them out, since at -O1 under ASan they take minutes each; the g++ build
# runs them, and the library code they call is under the sanitizers through the unit tests.
# Each driver's tests are registered when its target is built (LBDEM_SKIP_EXAMPLES may leave it out).
if(TARGET collapse AND TARGET lbdem-cg)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/collapse_smoke)
  add_test(NAME examples.collapse.short_run
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:collapse> -DOUT=${_out} -DCG=$<TARGET_FILE:lbdem-cg>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/collapse_smoke.cmake)
  add_test(NAME examples.collapse.unknown_flag COMMAND collapse --no-such-flag 1)
  add_test(NAME examples.collapse.bad_value COMMAND collapse --cells-per-diameter 1)
  set_tests_properties(examples.collapse.unknown_flag PROPERTIES WILL_FAIL TRUE LABELS unit)
  set_tests_properties(examples.collapse.bad_value PROPERTIES
    PASS_REGULAR_EXPRESSION "--cells-per-diameter = 1 must be >= 2" LABELS unit)
  set_tests_properties(examples.collapse.short_run PROPERTIES LABELS "unit;driver_run" TIMEOUT 300)
  # The paper's tank has side walls: a 3D column between frictional walls (no-slip for the fluid,
  # so particles and fluid agree that y is closed) on a rough base of fixed grains.
  add_test(NAME examples.collapse.channel_rough_base
    COMMAND collapse --dim 3 --side-walls 1 --rough-base 1 --t-end 0.01 --cells-per-diameter 4
            --length 0.015 --aspect 1 --tank-length 0.045 --slab-width 4 --vtk-every 0
            --out ${CMAKE_CURRENT_BINARY_DIR}/collapse_channel)
  set_tests_properties(examples.collapse.channel_rough_base PROPERTIES
    PASS_REGULAR_EXPRESSION "run-out \\(L_f - L_i\\)/L_i = " LABELS "unit;driver_run" TIMEOUT 300)

  # Restart: a short collapse killed with SIGKILL after its first checkpoint and restarted from it
  # ends exactly as the same run uninterrupted (outputs and summary); a restart with another
  # physics flag is refused. A run that diverges keeps its last checkpoint, writes failure.ckp and
  # exits with code 3.
  add_test(NAME examples.collapse.restart_after_kill
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:collapse>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/collapse_restart -DEVERY=0.03
            "-DARGS=--t-end;0.15;--length;0.015;--tank-length;0.045;--vtk-every;0.05;--cg-every;0.01;--snapshot-every;0.05"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/collapse_restart.cmake)
  set_tests_properties(examples.collapse.restart_after_kill PROPERTIES
    LABELS "unit;driver_run" TIMEOUT 300)
  add_test(NAME examples.collapse.failure_keeps_checkpoints
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:collapse>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/collapse_failure -DEVERY=0.001
            "-DARGS=--scheme;bb;--tau;0.6;--t-end;0.2;--length;0.015;--tank-length;0.045"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/collapse_failure.cmake)
  set_tests_properties(examples.collapse.failure_keeps_checkpoints PROPERTIES
    LABELS "unit;driver_run" TIMEOUT 300)
  add_test(NAME examples.collapse.checkpoint_by_wall_time
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:collapse>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/collapse_wall_checkpoint
            "-DARGS=--t-end;0.005;--length;0.015;--tank-length;0.045"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/collapse_wall_checkpoint.cmake)
  set_tests_properties(examples.collapse.checkpoint_by_wall_time PROPERTIES
    LABELS "unit;driver_run" TIMEOUT 300)

  # Rondon, Pouliquen & Aussillous 2011 (Phys. Fluids 23:073301): a submerged column prepared loose
  # runs out further than the same column prepared dense (dense ≈ half the loose run-out). Two
  # 1 s collapses (~5 min each on two cores): validation label.
  add_test(NAME examples.collapse.loose_runs_further_than_dense
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:collapse> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rondon
            -P ${CMAKE_CURRENT_SOURCE_DIR}/collapse_loose_dense.cmake)
  set_tests_properties(examples.collapse.loose_runs_further_than_dense PROPERTIES
    LABELS validation TIMEOUT 3600)

  # The paper's configuration (solver::PaperModel, --scheme paper) runs the main job's collapse to
  # its end: a short 2D run in CI; the default 2D collapse and a 3D slab at the paper's three
  # viscosities (0.05, 0.01, 0.001 Pa s; the LES is part of the model) under the validation label.
  function(lbdem_collapse_completes name labels timeout)
    add_test(NAME examples.collapse.${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:collapse>
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} -DLIMITER=1 "-DARGS=${ARGN}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/collapse_completes.cmake)
    set_tests_properties(examples.collapse.${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
  endfunction()
  lbdem_collapse_completes(paper_2d_short "unit;driver_run" 600 --scheme paper --t-end 0.05)
  foreach(eta 0.05 0.01 0.001)
    lbdem_collapse_completes(paper_2d_eta${eta} validation 3600 --scheme paper --viscosity ${eta})
    lbdem_collapse_completes(paper_slab_eta${eta} validation 7200 --scheme paper --viscosity ${eta}
                             --dim 3 --cells-per-diameter 5)
  endforeach()
endif()

# The copyable example runs (a bead settles through oil: its speed approaches the terminal one).
if(TARGET hello_coupled)
  add_test(NAME examples.hello_coupled.runs COMMAND hello_coupled
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(examples.hello_coupled.runs PROPERTIES LABELS "unit;driver_run" TIMEOUT 600
    PASS_REGULAR_EXPRESSION "t = 0.300 s  z = 0.00[0-9]+ m  v = -0.0[5-9][0-9]+ m/s")
endif()

# The drivers that instantiate every scheme dispatch to each family's translation unit: a short
# run of each family completes and prints its result.
if(TARGET drag_array)
  foreach(_scheme paper nt superposition mechsys bb)
    add_test(NAME examples.drag_array.${_scheme}
      COMMAND drag_array --phi 0.125 --cells 12 --max-steps 200 --scheme ${_scheme}
              --out ${CMAKE_CURRENT_BINARY_DIR}/drag_array_${_scheme})
    set_tests_properties(examples.drag_array.${_scheme} PROPERTIES LABELS "unit;driver_run"
      PASS_REGULAR_EXPRESSION "phi 0.125  L 12 .* K [0-9.]+ .*steps 200 \\(not converged\\)")
  endforeach()
endif()
# The paper's configuration resolves the drag of a random packing at 14 cells/d (phi = 0.55, the
# collapse's tau; +1.8 % for this packing, docs/validation-coupling.md): within 10 %.
if(TARGET drag_array)
  add_test(NAME examples.drag_array.random_packing_van_der_hoef
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:drag_array>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/drag_random -DTOL=0.1
            "-DARGS=--phi;0.55;--spheres;54;--seed;1;--cells-per-diameter;14;--tau;0.556;--u;5e-4;--scheme;paper;--max-steps;30000;--tolerance;1e-6"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/drag_random_reference.cmake)
  set_tests_properties(examples.drag_array.random_packing_van_der_hoef PROPERTIES
    LABELS "unit;driver_run" TIMEOUT 300)
endif()
if(TARGET settling_sphere)
  foreach(_scheme paper nt superposition bb)
    add_test(NAME examples.settling_sphere.${_scheme}
      COMMAND settling_sphere --case E2 --cells-per-diameter 8 --end-time 0.02 --scheme ${_scheme}
              --out ${CMAKE_CURRENT_BINARY_DIR}/settling_${_scheme})
    set_tests_properties(examples.settling_sphere.${_scheme} PROPERTIES LABELS "unit;driver_run"
      TIMEOUT 300)
  endforeach()
endif()

# The paper's configuration settles ten Cate et al.'s sphere, case E2 (Re 4.1), to a terminal
# velocity within 5 % of the measured maximum (~2 min on two cores): validation label.
if(TARGET settling_sphere)
  add_test(NAME examples.settling_sphere.paper_e2_terminal
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:settling_sphere>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/settling_paper_e2 "-DARGS=--case;E2;--scheme;paper"
            -DTOL=0.05 -P ${CMAKE_CURRENT_SOURCE_DIR}/settling_terminal.cmake)
  set_tests_properties(examples.settling_sphere.paper_e2_terminal PROPERTIES
    LABELS validation TIMEOUT 3600)
endif()
