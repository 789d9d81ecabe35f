lbdem_add_test(lbm_tests SOURCES test_collision.cpp test_poiseuille.cpp test_fluid.cpp test_limiter.cpp
               test_cavity.cpp test_taylor_green.cpp test_monitor.cpp)
lbdem_add_test(lbm_checkpoint_tests SOURCES test_fluid_checkpoint.cpp)
# Full-size runs: ctest -L validation (minutes).
lbdem_add_test(lbm_validation SOURCES test_validation.cpp LABELS validation)

# Compile-fail checks: the concept / static_assert messages a user sees for a wrong policy.
lbdem_add_compile_fail_test(lbm.compile_fail.mrt_d3q27 SOURCE compile_fail/mrt_d3q27.cpp
  EXPECT "no moment basis for this lattice.*for D3Q27 use BGK or TRT")
lbdem_add_compile_fail_test(lbm.compile_fail.not_an_operator SOURCE compile_fail/not_an_operator.cpp
  EXPECT "Collision must be a collision operator for this lattice")
lbdem_add_compile_fail_test(lbm.compile_fail.velocity_shift_trt SOURCE compile_fail/velocity_shift_trt.cpp
  EXPECT "velocity-shift force .VelocityShiftForce. needs a single-relaxation-time")
