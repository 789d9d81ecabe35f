#include "lbdem/units/converter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "warning_capture.hpp"

namespace {

using lbdem::InputError;
using lbdem::units::Collision;
using lbdem::units::Converter;
using lbdem::units::PhysicalInputs;
using lbdem::units::Quantity;
using lbdem_units_test::WarningCapture;

std::string error_of(const PhysicalInputs& in) {
  try {
    Converter c(in);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

// Water (nu = 1e-6 m^2/s, rho = 1000 kg/m^3) on 0.1 mm cells at U = 0.1 m/s with u_lattice =
// 0.05. By hand: dt = u_lat dx / U = 5e-5 s; nu_lat = nu dt / dx^2 = 0.005; tau = 3 nu_lat + 1/2
// = 0.515; Ma = 0.05 sqrt(3); velocity factor dx/dt = 2 m/s; pressure rho (dx/dt)^2 = 4000 Pa;
// force rho dx^4 / dt^2 = 4e-5 N; mass rho dx^3 = 1e-9 kg; acceleration dx/dt^2 = 4e4 m/s^2.
const PhysicalInputs water = {
    .dx = 1e-4, .nu = 1e-6, .rho = 1000.0, .velocity = 0.1, .u_lattice = 0.05};

TEST(Converter, WaterAtOneTenthMillimetreMatchesHandValues) {
  const Converter c(water);
  EXPECT_DOUBLE_EQ(c.dx(), 1e-4);
  EXPECT_DOUBLE_EQ(c.dt(), 5e-5);
  EXPECT_DOUBLE_EQ(c.nu_lattice(), 0.005);
  EXPECT_DOUBLE_EQ(c.tau(), 0.515);
  EXPECT_DOUBLE_EQ(c.omega(), 1.0 / 0.515);
  EXPECT_DOUBLE_EQ(c.u_lattice(), 0.05);
  EXPECT_DOUBLE_EQ(c.mach(), 0.05 * std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(c.factor(Quantity::length), 1e-4);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::time), 5e-5);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::velocity), 2.0);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::acceleration), 4e4);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::density), 1000.0);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::mass), 1e-9);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::force), 4e-5);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::torque), 4e-9);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::pressure), 4000.0);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::kinematic_viscosity), 2e-4);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::dynamic_viscosity), 0.2);
  // Consistency: the physical viscosities come back as the lattice ones.
  EXPECT_DOUBLE_EQ(c.to_lattice(Quantity::kinematic_viscosity, 1e-6), c.nu_lattice());
  EXPECT_DOUBLE_EQ(c.to_lattice(Quantity::dynamic_viscosity, 1e-3), c.nu_lattice());
  // Gravity in lattice units.
  EXPECT_DOUBLE_EQ(c.to_lattice(Quantity::acceleration, 9.81), 9.81 / 4e4);
  // Gauge pressure: cs^2 (rho - 1) x 4000 Pa.
  EXPECT_NEAR(c.pressure_from_density(1.003), 4.0, 1e-12);
  EXPECT_NEAR(c.density_from_pressure(4.0), 1.003, 1e-15);
  EXPECT_DOUBLE_EQ(c.reynolds(0.01), 1000.0);
}

TEST(Converter, RoundTripsEveryQuantityBothWays) {
  const Converter c(water);
  for (Quantity q :
       {Quantity::length, Quantity::time, Quantity::velocity, Quantity::acceleration,
        Quantity::density, Quantity::mass, Quantity::force, Quantity::torque, Quantity::pressure,
        Quantity::kinematic_viscosity, Quantity::dynamic_viscosity}) {
    for (double x : {1e-9, 0.37, 123.0}) {
      EXPECT_NEAR(c.to_physical(q, c.to_lattice(q, x)), x, 1e-15 * x);
      EXPECT_NEAR(c.to_lattice(q, c.to_physical(q, x)), x, 1e-15 * x);
    }
  }
}

TEST(Converter, EveryWayOfSettingTheTimeStepAgrees) {
  const Converter ref(water);
  PhysicalInputs by_mach = water;
  by_mach.u_lattice = 0.0;
  by_mach.mach = 0.05 * std::sqrt(3.0);
  PhysicalInputs by_tau = water;
  by_tau.u_lattice = 0.0;
  by_tau.tau = 0.515;
  PhysicalInputs by_dt = water;
  by_dt.u_lattice = 0.0;
  by_dt.dt = 5e-5;
  for (const auto& in : {by_mach, by_tau, by_dt}) {
    const Converter c(in);
    EXPECT_NEAR(c.dt(), ref.dt(), 1e-15);
    EXPECT_NEAR(c.tau(), ref.tau(), 1e-14);
    EXPECT_NEAR(c.u_lattice(), ref.u_lattice(), 1e-14);
  }
}

TEST(Converter, CellsPerDiameterGivesDxAndTheParticleReynoldsNumber) {
  // The paper's beads: d = 3 mm at 6 cells per diameter -> dx = 0.5 mm; water, tau = 0.6:
  // dt = (tau - 1/2) dx^2 / (3 nu) = 0.1 * 2.5e-7 / 3e-6 = 8.333e-3 s.
  const Converter c({.cells_per_diameter = 6.0,
                     .diameter = 3e-3,
                     .nu = 1e-6,
                     .rho = 1000.0,
                     .velocity = 0.005,
                     .tau = 0.6});
  EXPECT_DOUBLE_EQ(c.dx(), 5e-4);
  EXPECT_DOUBLE_EQ(c.dt(), 0.1 * 2.5e-7 / 3e-6);
  EXPECT_DOUBLE_EQ(c.cells_per_diameter(), 6.0);
  EXPECT_DOUBLE_EQ(c.particle_reynolds(), 15.0);
  EXPECT_DOUBLE_EQ(c.u_lattice(), 0.005 * c.dt() / 5e-4);  // 0.0833
}

TEST(Converter, TwoDimensionalFactorsArePerUnitDepth) {
  PhysicalInputs in = water;
  in.dimension = 2;
  const Converter c(in);
  EXPECT_DOUBLE_EQ(c.factor(Quantity::mass), 1000.0 * 1e-8);             // kg/m
  EXPECT_DOUBLE_EQ(c.factor(Quantity::force), 1000.0 * 1e-12 / 2.5e-9);  // N/m
  EXPECT_DOUBLE_EQ(c.factor(Quantity::pressure), 4000.0);
}

TEST(Converter, RefusesTauAtOneHalfAndMachAboveTheLimit) {
  PhysicalInputs in = water;
  in.u_lattice = 0.0;
  in.tau = 0.5;
  EXPECT_EQ(error_of(in),
            "lbdem: relaxation time tau = 0.5 must be > 1/2 (lattice viscosity cs^2 (tau - 1/2) "
            "must be positive): raise u_lattice or the time step, or refine dx");
  in.tau = -2.0;  // a negative tau is refused as such, not mistaken for "not given"
  EXPECT_EQ(error_of(in),
            "lbdem: relaxation time tau = -2 must be > 1/2 (lattice viscosity cs^2 (tau - 1/2) "
            "must be positive): raise u_lattice or the time step, or refine dx");
  in.tau = 0.0;
  in.u_lattice = 0.3;
  EXPECT_EQ(error_of(in),
            "lbdem: lattice velocity u = 0.3 (Mach 0.5196152423) exceeds the limit Mach 0.5 (u = "
            "0.2886751346): lower the target u_lattice or the time step");
  // tau given with a velocity too fast for the resulting time step: tau = 2 gives
  // dt = 1.5 / 3 * 1e-8 / 1e-6 = 5e-3 s, u_lat = 0.1 * 5e-3 / 1e-4 = 5.
  in.u_lattice = 0.0;
  in.tau = 2.0;
  EXPECT_NE(error_of(in).find("lattice velocity u = 5 (Mach"), std::string::npos) << error_of(in);
}

TEST(Converter, WarnsForSmallTauWithBgkFastFlowAndCoarseParticles) {
  WarningCapture w;
  // u_lattice = 0.0102 -> nu_lat = 0.00102, tau = 0.50306 (BGK warning, not for TRT).
  PhysicalInputs in = water;
  in.u_lattice = 0.0102;
  { const Converter c(in); }
  ASSERT_EQ(w.seen.size(), 1U);
  EXPECT_NE(w.seen[0].find("with BGK is close to its stability limit"), std::string::npos);
  in.collision = Collision::trt;
  { const Converter c(in); }
  EXPECT_EQ(w.seen.size(), 1U);
  in.u_lattice = 0.12;
  { const Converter c(in); }
  ASSERT_EQ(w.seen.size(), 2U);
  EXPECT_NE(w.seen[1].find("lattice velocity u = 0.12 > 0.1"), std::string::npos) << w.seen[1];
  in.u_lattice = 0.05;
  in.diameter = 4e-4;  // 4 cells
  { const Converter c(in); }
  ASSERT_EQ(w.seen.size(), 3U);
  EXPECT_EQ(w.seen[2],
            "a particle spans only 4 cells per diameter (< 6): drag and torque from the coupling "
            "will be inaccurate");
}

TEST(Converter, BadInputsAreClearErrors) {
  PhysicalInputs in = water;
  in.u_lattice = 0.0;
  EXPECT_EQ(error_of(in),
            "lbdem: give exactly one of u_lattice, mach, tau or dt to set the time step; got none");
  in.u_lattice = 0.05;
  in.tau = 0.6;
  EXPECT_EQ(error_of(in),
            "lbdem: give exactly one of u_lattice, mach, tau or dt to set the time step; got "
            "u_lattice, tau");
  in = water;
  in.cells_per_diameter = 6;
  EXPECT_EQ(error_of(in),
            "lbdem: give exactly one of dx or cells_per_diameter (with diameter); got both");
  in.dx = 0;
  EXPECT_EQ(error_of(in), "lbdem: cells_per_diameter = 6 needs the particle diameter");
  in = water;
  in.velocity = 0;
  EXPECT_EQ(error_of(in), "lbdem: u_lattice needs the characteristic velocity");
  in = water;
  in.nu = -1e-6;
  EXPECT_EQ(error_of(in), "lbdem: kinematic viscosity nu = -1e-06 m^2/s must be > 0 (water: 1e-6)");
  in = water;
  in.rho = 0;
  EXPECT_EQ(error_of(in), "lbdem: fluid density rho = 0 kg/m^3 must be > 0 (water: 1000)");
  in = water;
  in.dx = -1e-4;
  EXPECT_EQ(error_of(in), "lbdem: dx = -0.0001 must be > 0 (or 0 = not given)");
  in = water;
  in.dimension = 1;
  EXPECT_EQ(error_of(in), "lbdem: dimension = 1 must be 2 or 3");
}

TEST(Converter, DemSubstepsIsTheCeilingOfTheRatio) {
  const Converter c(water);              // dt = 5e-5 s
  EXPECT_EQ(c.dem_substeps(1e-5), 5);    // exact ratio: no extra step from round-off
  EXPECT_EQ(c.dem_substeps(1.1e-5), 5);  // 4.55 -> 5
  EXPECT_EQ(c.dem_substeps(0.9e-5), 6);  // 5.56 -> 6
  EXPECT_EQ(c.dem_substeps(1e-3), 1);    // DEM step longer than the LBM step: one sub-step
  EXPECT_THROW((void)c.dem_substeps(0.0), InputError);
}

TEST(Converter, SummaryJsonHasTheDerivedParameters) {
  const Converter c(water);
  const lbdem::io::Json j = c.to_json();
  EXPECT_DOUBLE_EQ(j["tau"].as_double(), 0.515);
  EXPECT_DOUBLE_EQ(j["dt_s"].as_double(), 5e-5);
  EXPECT_DOUBLE_EQ(j["factors"]["force_N"].as_double(), 4e-5);
  EXPECT_EQ(j["collision"].as_string(), "bgk");
}

}  // namespace
