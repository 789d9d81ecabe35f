#include "lbdem/units/guard.hpp"

#include <gtest/gtest.h>

#include <string>

#include "warning_capture.hpp"

namespace {

using lbdem::InputError;
using lbdem::units::check_lattice_velocity;
using lbdem::units::check_particle_resolution;
using lbdem::units::check_tau;
using lbdem::units::Collision;
using lbdem_units_test::WarningCapture;

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(Guard, TauAtOrBelowOneHalfIsRefusedForEveryOperator) {
  for (Collision c : {Collision::bgk, Collision::trt, Collision::mrt}) {
    EXPECT_EQ(error_of([&] { check_tau(0.5, c); }),
              "lbdem: relaxation time tau = 0.5 must be > 1/2 (lattice viscosity cs^2 (tau - 1/2) "
              "must be positive): raise u_lattice or the time step, or refine dx");
    EXPECT_THROW(check_tau(0.3, c), InputError);
    EXPECT_THROW(check_tau(std::nan(""), c), InputError);
  }
}

TEST(Guard, TauBelow051WarnsWithBgkOnly) {
  WarningCapture w;
  check_tau(0.505, Collision::bgk);
  ASSERT_EQ(w.seen.size(), 1U);
  EXPECT_EQ(w.seen[0],
            "tau = 0.505 < 0.51 with BGK is close to its stability limit; use TRT or MRT, or "
            "raise tau");
  check_tau(0.505, Collision::trt);
  check_tau(0.505, Collision::mrt);
  check_tau(0.51, Collision::bgk);
  EXPECT_EQ(w.seen.size(), 1U);
}

TEST(Guard, LatticeVelocityWarnsAbove01AndIsRefusedAboveMach05) {
  WarningCapture w;
  check_lattice_velocity(0.1);
  EXPECT_TRUE(w.seen.empty());
  check_lattice_velocity(0.15);
  ASSERT_EQ(w.seen.size(), 1U);
  EXPECT_EQ(w.seen[0],
            "lattice velocity u = 0.15 > 0.1: compressibility errors grow like Mach^2 (Mach "
            "0.2598076211)");
  // The limit is Mach 0.5, u = 0.5 / sqrt(3) = 0.288675.
  EXPECT_NO_THROW(check_lattice_velocity(0.2886));
  EXPECT_EQ(error_of([] { check_lattice_velocity(0.29); }),
            "lbdem: lattice velocity u = 0.29 (Mach 0.5022947342) exceeds the limit Mach 0.5 (u = "
            "0.2886751346): lower the target u_lattice or the time step");
  EXPECT_THROW(check_lattice_velocity(-0.01), InputError);
}

TEST(Guard, ParticleResolution) {
  WarningCapture w;
  check_particle_resolution(6.0);
  EXPECT_TRUE(w.seen.empty());
  check_particle_resolution(4.5);
  ASSERT_EQ(w.seen.size(), 1U);
  EXPECT_EQ(w.seen[0],
            "a particle spans only 4.5 cells per diameter (< 6): drag and torque from the "
            "coupling will be inaccurate");
  EXPECT_EQ(error_of([] { check_particle_resolution(0.0); }),
            "lbdem: cells per particle diameter = 0 must be > 0");
}

}  // namespace
