// Solver<Model>: composition (a dry model holds no lattice, a fluid-only model no particles),
// the physics of each variant in closed form, momentum conservation of the coupled step, the
// guards.
#include "lbdem/solver.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include <string>
#include <vector>

#include "lbdem/lbm.hpp"
#include "lbdem/solver/periodic_settling.hpp"
#include "scenes.hpp"

namespace {
using namespace lbdem;
using lattice::D2Q9;
using lattice::D3Q19;
using test::bed_max_speed;
using test::glass;
using test::Psm3;
using test::Tank;

using Dry = solver::DryModel<double, 3, dem::PaperLaw>;
using Wet2 = solver::FluidModel<double, D2Q9, lbm::TRT<D2Q9, double>>;

template <class E, class F>
void expect_error(F&& f, const std::string& text) {
  try {
    f();
    FAIL() << "expected an error containing \"" << text << "\"";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(Solver, DryModelHoldsNoLattice) {
  using S = solver::Solver<Dry>;
  static_assert(!S::has_fluid && S::has_particles && !S::coupled);
  static_assert(std::is_same_v<S::fluid_type, solver::detail::Empty>);
  static_assert(!solver::Solver<Wet2>::has_particles && solver::Solver<Wet2>::has_fluid);
  static_assert(solver::Solver<Psm3>::coupled);
  // No population storage, no fluid object: the solver is the DEM system, its settings, a few
  // scalars and (empty) staging vectors (the margin is for those, not for any fluid member).
  EXPECT_LE(sizeof(S), sizeof(S::dem_type) + sizeof(solver::Settings) + 256)
      << "sizeof(Solver<Dry>) = " << sizeof(S);
  EXPECT_GT(sizeof(solver::Solver<Psm3>), sizeof(S) + sizeof(solver::Solver<Psm3>::fluid_type) / 2);
}

// Free fall: velocity Verlet is exact for a constant force, v = g t, z = z0 + g t²/2.
TEST(Solver, DryFreeFall) {
  dem::Domain<double, 3> box;
  box.lo = Vec<double, 3>::Zero();
  box.hi = Vec<double, 3>::Constant(1.0);
  solver::Solver<Dry> s(box, 1e-3);
  const int m = s.dem().add_material(glass());
  s.dem().add_particle(Vec<double, 3>(0.5, 0.5, 0.9), Vec<double, 3>::Zero(), 0.01, m);
  s.gravity = Vec<double, 3>(0, 0, -9.81);
  s.run(100);
  EXPECT_NEAR(s.dem().particles.velocity(0)[2], -9.81 * 0.1, 1e-12);
  EXPECT_NEAR(s.dem().particles.position(0)[2], 0.9 - 0.5 * 9.81 * 0.01, 1e-12);
}

// Fluid only, uniform acceleration a in a periodic box: the Guo force adds a Δt of momentum per
// step exactly; the (half-force-shifted) velocity after N steps is (N + 1/2) a Δt.
TEST(Solver, FluidOnlyUniformAcceleration) {
  lbm::Domain<2> d;
  d.size = {8, 6, 1};
  const solver::FluidUnits u{1e-4, 1e-3, 1000};
  solver::Solver<Wet2> s(d, u, lbm::TRT<D2Q9, double>(0.8));
  s.fluid_acceleration = Vec<double, 2>(2e-3, -1e-3);
  s.run(50);
  const double lat = u.dt * u.dt / u.dx;
  const auto v = s.fluid().velocity(3, 2);
  EXPECT_NEAR(v[0], 50.5 * 2e-3 * lat, 1e-14);
  EXPECT_NEAR(v[1], -50.5 * 1e-3 * lat, 1e-14);
}

struct Box3 {
  dem::Domain<double, 3> dem;
  lbm::Domain<3> fluid;
  solver::FluidUnits units;
};
Box3 periodic_box(index_t n, double dx, double dt) {
  Box3 b;
  b.dem.lo = Vec<double, 3>::Zero();
  b.dem.hi = Vec<double, 3>::Constant(double(n) * dx);
  b.dem.periodic = {true, true, true};
  b.fluid.size = {n, n, n};
  b.units = {dx, dt, 1000};
  return b;
}

// Closed periodic box, fluid + two particles moving under gravity (buoyancy mode: the fluid has
// no gravity, the particles feel (m − ρ_f V) g). The only external impulse is Σ (m − ρ_f V) g t:
// fluid + particle momentum must change by exactly that (to round-off), which also checks the
// sign of the hydrodynamic force and the unit conversion.
template <class Model>
void coupled_momentum_balance() {
  const double dx = 1e-4, nu = 1e-6, tau = 0.65;
  const double dt = (tau - 0.5) / 3 * dx * dx / nu;
  auto b = periodic_box(16, dx, dt);
  solver::Solver<Model> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(tau));
  const int m = s.dem().add_material(glass());
  s.dem().add_particle(Vec<double, 3>(4.2e-4, 5.1e-4, 6.3e-4), Vec<double, 3>(1e-3, 0, -2e-3),
                       2.6e-4, m);
  s.dem().add_particle(Vec<double, 3>(1.2e-3, 1.1e-3, 1.0e-3), Vec<double, 3>(-1e-3, 1e-3, 0),
                       2.1e-4, m);
  s.dem().particles.set_omega(0, Vec<double, 3>(3, -2, 1));
  s.gravity = Vec<double, 3>(0, 0, -2.0);
  s.settings.min_cells_per_diameter = 4;  // small on purpose: exchange, not accuracy

  auto total = [&] { return test::total_momentum(s); };
  const Vec<double, 3> p0 = total();
  const int steps = 40;
  s.run(steps);
  EXPECT_GT(s.dem_substeps(), 1) << "the test must exercise sub-cycling";
  Vec<double, 3> impulse = Vec<double, 3>::Zero();
  for (index_t i = 0; i < 2; ++i)
    impulse += (s.dem().particles.mass[std::size_t(i)] - 1000 * s.dem().particles.volume(i)) *
               s.gravity * (steps * dt);
  const Vec<double, 3> change = total() - p0;
  // The hydrodynamic force is a real part of the balance (not ~0):
  EXPECT_GT(s.dem().particles.f_ext[2][0], 1e-3 * s.dem().particles.mass[0] * 2.0);
  EXPECT_LT((change - impulse).norm(), 1e-12 * p0.norm())
      << "change " << change.transpose() << " impulse " << impulse.transpose();
}

TEST(Solver, CoupledMomentumBalance) { coupled_momentum_balance<Psm3>(); }

// Bounce-back with Ladd's force: the link exchange, the covering and the refill keep the balance.
TEST(Solver, CoupledMomentumBalanceBounceBack) {
  coupled_momentum_balance<
      solver::Model<double, D3Q19, lbm::BGK<D3Q19, double>, lbm::AA, dem::PaperLaw,
                    coupling::BounceBack<coupling::ForceLadd>>>();
}

// The same balance for disks (D2Q9; mass, force and momentum per unit depth, scalar torque).
TEST(Solver, CoupledMomentumBalance2D) {
  using Psm2 = solver::Model<
      double, D2Q9, lbm::MRT<D2Q9, double>, lbm::AA, dem::PaperLaw,
      coupling::Psm<coupling::PlaneCut, coupling::WeightLinear, coupling::SolidSuperposition>>;
  const double dx = 1e-4, nu = 1e-6, tau = 0.7;
  const double dt = (tau - 0.5) / 3 * dx * dx / nu;
  dem::Domain<double, 2> box;
  box.hi = Vec<double, 2>(24 * dx, 20 * dx);
  box.periodic = {true, true};
  lbm::Domain<2> fd;
  fd.size = {24, 20, 1};
  solver::Solver<Psm2> s(box, fd, {dx, dt, 1000}, lbm::MRT<D2Q9, double>(tau));
  const int m = s.dem().add_material(glass());
  s.dem().add_particle(Vec<double, 2>(6e-4, 7e-4), Vec<double, 2>(2e-3, -1e-3), 3.5e-4, m);
  s.dem().add_particle(Vec<double, 2>(1.7e-3, 1.3e-3), Vec<double, 2>(-1e-3, 0), 3.1e-4, m);
  s.dem().particles.set_omega(0, dem::Ang<double, 2>::Constant(5.0));
  s.gravity = Vec<double, 2>(0.5, -2.0);
  auto total = [&] { return test::total_momentum(s); };
  const Vec<double, 2> p0 = total();
  const int steps = 40;
  s.run(steps);
  Vec<double, 2> impulse = Vec<double, 2>::Zero();
  for (index_t i = 0; i < 2; ++i)
    impulse += (s.dem().particles.mass[std::size_t(i)] - 1000 * s.dem().particles.volume(i)) *
               s.gravity * (steps * dt);
  const Vec<double, 2> change = total() - p0;
  EXPECT_GT(std::abs(s.dem().particles.t_ext[0][0]), 0.0) << "the spinning disk feels a torque";
  EXPECT_LT((change - impulse).norm(), 1e-12 * p0.norm())
      << "change " << change.transpose() << " impulse " << impulse.transpose();
}

TEST(Solver, GuardsAndInputErrors) {
  const double dx = 1e-4;
  auto b = periodic_box(12, dx, 1e-3);
  {
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
    auto light = glass();
    light.density = 500;  // rho_s / rho_f = 0.5
    const int m = s.dem().add_material(light);
    s.dem().add_particle(Vec<double, 3>::Constant(6e-4), Vec<double, 3>::Zero(), 3e-4, m);
    expect_error<InputError>([&] { s.initialize(); },
                             "density ratio rho_s/rho_f = 0.5, below the stable limit");
  }
  {
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
    const int m = s.dem().add_material(glass());
    s.dem().add_particle(Vec<double, 3>::Constant(6e-4), Vec<double, 3>::Zero(), 2e-4, m);
    std::vector<std::string> warnings;
    set_warning_handler([&](const std::string& w) { warnings.push_back(w); });
    s.initialize();
    set_warning_handler(nullptr);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("spans 4 cells per diameter, fewer than 6"), std::string::npos)
        << warnings[0];
  }
  auto wrong = b;
  wrong.fluid.size[1] = 11;
  expect_error<InputError>(
      [&] {
        solver::Solver<Psm3> s(wrong.dem, wrong.fluid, wrong.units, lbm::BGK<D3Q19, double>(0.8));
      },
      "must span the DEM domain along axis 1");
  auto mixed = b;
  mixed.dem.periodic[2] = false;
  expect_error<InputError>(
      [&] {
        solver::Solver<Psm3> s(mixed.dem, mixed.fluid, mixed.units, lbm::BGK<D3Q19, double>(0.8));
      },
      "axis 2 is not periodic for the particles but periodic for the fluid");
  auto bad = b;
  bad.units.rho = -1;
  expect_error<InputError>(
      [&] { solver::Solver<Psm3> s(bad.dem, bad.fluid, bad.units, lbm::BGK<D3Q19, double>(0.8)); },
      "fluid density rho = -1 kg/m^3 must be finite and > 0");
}

// The fluid sees particles of radius ratio × r (2D packings need it to keep pores open): the
// mapped solid volume is 4/3 π (ratio r/Δx)³ cell volumes, within one cell volume (the coverage
// estimator's accuracy); a ratio outside (0, 1] is refused.
TEST(Solver, HydrodynamicRadiusRatioShrinksTheMappedParticle) {
  const double dx = 1e-4;
  auto b = periodic_box(16, dx, 1e-3);
  solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
  const int m = s.dem().add_material(glass());
  s.dem().add_particle(Vec<double, 3>::Constant(8e-4), Vec<double, 3>::Zero(), 3e-4, m);
  s.settings.min_cells_per_diameter = 0;
  s.settings.hydrodynamic_radius_ratio = 0.8;
  s.step();
  const double rh = 0.8 * 3.0;  // cells
  EXPECT_NEAR(s.coupling().coverage().covered_volume(0),
              4.0 / 3.0 * std::numbers::pi * rh * rh * rh, 1.0);
  s.settings.hydrodynamic_radius_ratio = 1.5;
  expect_error<InputError>([&] { s.initialize(); },
                           "hydrodynamic radius ratio = 1.5 must be in (0, 1]");
}

TEST(Solver, BedAtRestStaysAtRest) {
  const double v = bed_max_speed(2000);
  EXPECT_LT(v, 1e-12) << "max particle speed " << v << " m/s after 2000 steps";
}

// Bounce-back: fluid at rest pushes on a closed staircase surface with Σ_links 2 w_i ρ c_i = 0.
TEST(Solver, BedAtRestStaysAtRestBounceBack) {
  const double v = bed_max_speed<test::BounceBack3>(2000);
  EXPECT_LT(v, 1e-12) << "max particle speed " << v << " m/s after 2000 steps";
}

// Gravity in both phases: the fluid builds its hydrostatic pressure gradient and the PSM force on
// a sphere resting on the floor carries the buoyancy ρ_f V g (no buoyancy term in the DEM).
TEST(Solver, HydrostaticBuoyancyInBothMode) {
  const double dx = 1e-4, r = 4e-4;
  // nu = 1e-4 m^2/s gives dt = 1e-5 s and a lattice gravity of 1e-5: the hydrostatic density
  // varies by 3 g H = 6e-4 over the tank (water's nu would make it 0.1 per step: no LBM).
  Tank<> t(24, 20, dx, 0.8, 1e-4);
  auto& s = t.s;
  auto mat = glass();
  mat.stiffness = 20;
  const int m = s.dem().add_material(mat);
  test::add_floor(s, m);
  s.gravity = Vec<double, 3>(0, 0, -9.81);
  s.settings.gravity_mode = solver::GravityMode::both;
  const double V = 4.0 / 3 * M_PI * r * r * r;
  // Resting on the floor at the overlap that balances the buoyant weight (m − ρ_f V) g.
  const double delta = (2500 - 1000) * V * 9.81 / mat.stiffness;
  s.dem().add_particle(Vec<double, 3>(12 * dx, 12 * dx, r - delta), Vec<double, 3>::Zero(), r, m);
  s.run(1500);
  const double ratio = s.dem().particles.f_ext[2][0] / (1000 * V * 9.81);
  // In static equilibrium each covered cell balances -grad p + (1 - B) rho g + f_solid = 0, so the
  // particle carries rho g sum_cells B, not rho g V: the weighting decides the buoyancy.
  double sum_b = 0;
  for (const auto& run : s.fluid().runs())
    for (index_t c = run.begin; c < run.end; ++c) sum_b += s.coupling().weight_sum(c, 0.8);
  const double expected = sum_b * dx * dx * dx / V;
  if (std::getenv("LBDEM_PRINT"))
    std::printf("buoyancy ratio %.5f, sum B / V %.5f\n", ratio, expected);
  EXPECT_NEAR(ratio, expected, 0.01);
}

// ---------------------------------------------------------------- virtual mass
// Virtual mass after Schwarz, Kempe & Fröhlich 2015 (J. Comput. Phys. 281:591): inertia
// m + C_m ρ_f V, and C_m ρ_f V (v^n − v^(n−1))/Δt returned explicitly. Summed over a run the
// returned impulses telescope, so the momentum balance of CoupledMomentumBalance holds up to
// the last step's term: Δ(fluid + particles) − external impulse = −Σ_p m_a,p (v_N − v_(N−1)),
// exactly (to round-off). This checks the inertia, the sign and the Δt of the returned force.
TEST(Solver, VirtualMassMomentumBalance) {
  const double dx = 1e-4, nu = 1e-6, tau = 0.65;
  const double dt = (tau - 0.5) / 3 * dx * dx / nu;
  auto b = periodic_box(16, dx, dt);
  solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(tau));
  auto light = glass();
  light.density = 600;  // ρ_s/ρ_f = 0.6: refused without virtual mass
  const int m = s.dem().add_material(light);
  s.dem().add_particle(Vec<double, 3>(4.2e-4, 5.1e-4, 6.3e-4), Vec<double, 3>(1e-3, 0, -2e-3),
                       2.6e-4, m);
  s.dem().add_particle(Vec<double, 3>(1.2e-3, 1.1e-3, 1.0e-3), Vec<double, 3>(-1e-3, 1e-3, 0),
                       2.1e-4, m);
  s.dem().particles.set_omega(0, Vec<double, 3>(3, -2, 1));
  s.gravity = Vec<double, 3>(0, 0, -2.0);
  s.settings.min_cells_per_diameter = 4;
  s.settings.added_mass_coefficient = 0.5;
  const auto& P = s.dem().particles;
  auto total = [&] { return test::total_momentum(s); };
  const Vec<double, 3> p0 = total();
  const int steps = 40;
  s.run(steps - 1);
  std::vector<Vec<double, 3>> before{P.velocity(0), P.velocity(1)};
  s.step();
  Vec<double, 3> impulse = Vec<double, 3>::Zero(), last = Vec<double, 3>::Zero();
  for (index_t i = 0; i < 2; ++i) {
    const double V = P.volume(i);
    impulse += (P.mass[std::size_t(i)] - 1000 * V) * s.gravity * (steps * dt);
    last += 0.5 * 1000 * V * (P.velocity(i) - before[std::size_t(i)]);
    // the integrator runs with m + m_a
    EXPECT_NEAR(1 / P.inv_mass[std::size_t(i)], P.mass[std::size_t(i)] + 0.5 * 1000 * V,
                1e-12 * P.mass[std::size_t(i)]);
  }
  const Vec<double, 3> change = total() - p0;
  ASSERT_GT(last.norm(), 1e-6 * p0.norm()) << "the returned term must matter in this test";
  EXPECT_LT((change - (impulse - last)).norm(), 1e-12 * p0.norm())
      << "change " << change.transpose() << " impulse " << impulse.transpose() << " last "
      << last.transpose();
  // Off again: the body's own inertia comes back at the next initialize().
  s.settings.added_mass_coefficient = 0;
  s.settings.min_density_ratio = 0.5;
  s.initialize();
  EXPECT_EQ(P.inv_mass[0], 1 / P.mass[0]);
}

// A fixed grain (a rough base) in a coupled solver: it feels the fluid but does not move, and
// virtual mass, which only the free grains take, must not refuse it. The free grain next to it
// still integrates with m + m_a.
TEST(Solver, FixedGrainStaysPutAndTakesNoAddedMass) {
  const double dx = 1e-4, nu = 1e-6, tau = 0.65;
  const double dt = (tau - 0.5) / 3 * dx * dx / nu;
  auto b = periodic_box(16, dx, dt);
  solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(tau));
  const int m = s.dem().add_material(glass());
  const Vec<double, 3> at(4.2e-4, 5.1e-4, 6.3e-4);
  s.dem().add_particle(at, Vec<double, 3>::Zero(), 2.6e-4, m);
  s.dem().add_particle(Vec<double, 3>(1.2e-3, 1.1e-3, 1.0e-3), Vec<double, 3>(-1e-3, 1e-3, 0),
                       2.1e-4, m);
  s.dem().particles.fix(0);
  s.gravity = Vec<double, 3>(0, 0, -2.0);
  s.settings.min_cells_per_diameter = 4;
  s.settings.added_mass_coefficient = 0.5;
  s.run(20);
  const auto& P = s.dem().particles;
  EXPECT_TRUE(P.position(0) == at);
  EXPECT_TRUE(P.velocity(0).isZero(0.0));
  EXPECT_EQ(P.inv_mass[0], 0.0);
  EXPECT_NEAR(1 / P.inv_mass[1], P.mass[1] + 0.5 * 1000 * P.volume(1), 1e-12 * P.mass[1]);
  EXPECT_GT((P.velocity(1) - Vec<double, 3>(-1e-3, 1e-3, 0)).norm(), 1e-6);  // the free one moved
}

// A sphere rising (ρ_s/ρ_f = 0.5) or settling (2, 4) in a periodic cube at 7.9 cells per
// diameter, φ = 0.064 (solver/periodic_settling.hpp; NT operator, B = ε, BGK τ = 1), one buoyant
// weight for every ratio. Without virtual mass the light sphere diverges within ~15 steps (the
// explicit coupling's d' = −(ρ_f V/m) d); with C_m = 1/2 it reaches the same steady drag as the
// heavy ones. Virtual mass leaves the steady physics alone: K with and without it agree to 1e-3
// (measured 1e-5 to 2e-4). K against Zick & Homsy 1982 (Table 2, tests/data/
// zick_homsy_drag_dilute.csv: K = 2.81 at φ = 0.064): measured 2.700 (−3.9 %; the fixed sphere
// of drag_array at the same resolution gives 2.699, docs/validation-coupling.md); band
// [−5.5, −2.5] %.
TEST(Solver, VirtualMassStabilisesALightSphereAndKeepsTheDrag) {
  using NT =
      coupling::Psm<coupling::PlaneCut, coupling::WeightLinear, coupling::SolidNobleTorczynski>;
  using C = lbm::BGK<D3Q19, double>;
  auto run = [](double ratio, double cm, long steps, double guard = -1) {
    solver::PeriodicSettlingCase c;
    c.density_ratio = ratio;
    c.added_mass_coefficient = cm;
    c.steps = steps;
    c.average_over = std::min(200L, steps);
    c.min_density_ratio = guard;
    return solver::periodic_settling<C, NT>(c);
  };
  const double K_zh = 2.81;
  const auto refused = run(0.5, 0, 100);
  EXPECT_FALSE(refused.stable);
  EXPECT_NE(refused.failure.find("below the stable limit 1"), std::string::npos) << refused.failure;
  const auto diverged = run(0.5, 0, 100, /*guard off*/ 0);
  EXPECT_FALSE(diverged.stable);
  EXPECT_LT(diverged.steps, 50);
  EXPECT_NE(diverged.failure.find("diverged"), std::string::npos) << diverged.failure;

  const long steps = 2400;
  const auto light = run(0.5, 0.5, steps);
  ASSERT_TRUE(light.stable) << light.failure;
  EXPECT_LT(light.change, 2e-3) << "not steady";
  for (const double ratio : {2.0, 4.0}) {
    const auto plain = run(ratio, 0, steps);
    const auto vm = run(ratio, 0.5, steps);
    ASSERT_TRUE(plain.stable && vm.stable) << plain.failure << vm.failure;
    EXPECT_LT(plain.change, 2e-3) << "not steady at ratio " << ratio;
    EXPECT_NEAR(vm.K / plain.K, 1, 1e-3) << "ratio " << ratio << ": " << vm.K << " vs " << plain.K;
    EXPECT_NEAR(light.K / plain.K, 1, 2e-3) << "ratio 0.5 (C_m 0.5) against " << ratio;
    const double err = plain.K / K_zh - 1;
    EXPECT_GT(err, -0.055) << "K = " << plain.K;
    EXPECT_LT(err, -0.025) << "K = " << plain.K;
  }
}

// Rotation: the fully covered cells also take the particle's spin each step, so the explicit
// torque has the same instability (interior fluid inertia / particle inertia = ρ_f/ρ_s). A sphere
// of ρ_s/ρ_f = 0.3 spinning in still fluid (periodic 16³, a = 4 cells, τ = 1): without virtual mass
// its spin grows without bound (past 10 ω_0 within 200 steps); with C_m = 1/2 (added inertia
// C_m ρ_f V I/m) it decays (|ω| never above ω_0, below 1 % of ω_0 after 200 steps; the Stokes
// spin-down time I/(8πμa³) is ~2 steps here).
TEST(Solver, VirtualMassStabilisesALightSpinningSphere) {
  auto spin = [](double cm) {
    auto b = periodic_box(16, 1.0, 1.0);
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(1.0));
    auto mat = glass();
    mat.density = 300;
    mat.stiffness = 1e-9;
    const int m = s.dem().add_material(mat);
    s.dem().settings.skin = 0.05;
    s.dem().add_particle(Vec<double, 3>::Constant(7.7), Vec<double, 3>::Zero(), 3.95, m);
    const double w0 = 1e-3;
    s.dem().particles.set_omega(0, Vec<double, 3>(0, 0, w0));
    s.settings.dem_substeps = 1;
    s.settings.min_density_ratio = 0;
    s.settings.added_mass_coefficient = cm;
    double wmax = 0;
    try {
      for (int k = 0; k < 200 && wmax < 1e3 * w0; ++k) {
        s.step();
        wmax = std::max(wmax, s.dem().particles.omega(0).norm());
      }
    } catch (const StabilityError&) {
      wmax = INFINITY;
    }
    return std::pair{wmax / w0, s.dem().particles.omega(0).norm() / w0};
  };
  const auto [grow, grow_end] = spin(0);
  EXPECT_GT(grow, 10) << "no virtual mass: the spin should grow";
  const auto [vm_max, vm_end] = spin(0.5);
  EXPECT_LE(vm_max, 1.0);
  EXPECT_LT(vm_end, 1e-2);
}

// Contacts with virtual mass: a light sphere (ρ_s/ρ_f = 0.5, C_m = 1/2) released 2 cells below the
// ceiling of a closed tank (24³, periodic in x and y, τ = 0.8) rises, hits the ceiling wall (108
// DEM sub-steps per LBM step, damped contact) and comes to rest there: its speed decays (measured
// 6e-9 m/s at step 750, 6e-10 at step 1500; the scale of motion is 5e-3 m/s). A contact impulse
// reaches the particle as J/(m + m_a) in its step and the rest over the next steps; this checks
// that the lagged return term does not pump the contact. Without virtual mass the same sphere
// diverges (leaves the box at step ~1800; not run here).
TEST(Solver, VirtualMassLightSphereComesToRestAgainstTheCeiling) {
  const double dx = 1e-4, r = 4e-4;
  Tank t(24, 24, dx, 0.8, 1e-6);
  auto& s = t.s;
  auto mat = glass();
  mat.density = 500;
  mat.stiffness = 20;
  mat.tangential_damping_ratio = 1;
  const int m = s.dem().add_material(mat);
  dem::Wall<double, 3> top;
  top.point = Vec<double, 3>(0, 0, 24 * dx);
  top.normal = -Vec<double, 3>::UnitZ();
  top.material = m;
  s.dem().add_wall(top);
  s.gravity = Vec<double, 3>(0, 0, -9.81);
  s.settings.added_mass_coefficient = 0.5;
  s.dem().add_particle(Vec<double, 3>(12 * dx, 12 * dx, 24 * dx - r - 2 * dx),
                       Vec<double, 3>::Zero(), r, m);
  double v_half = 0;
  for (int k = 1; k <= 1000; ++k) {
    s.step();
    if (k == 500) v_half = s.dem().particles.velocity(0).norm();
  }
  const double v = s.dem().particles.velocity(0).norm();
  const double gap = 24 * dx - s.dem().particles.position(0)[2] - r;
  EXPECT_LT(std::abs(gap), 1e-3 * r) << "the sphere must rest against the ceiling";
  EXPECT_LT(v, 1e-8);
  EXPECT_LT(v, 0.5 * v_half) << "speed " << v_half << " at step 500, " << v << " at 1000";
}

TEST(Solver, VirtualMassInputErrors) {
  const double dx = 1e-4;
  auto b = periodic_box(12, dx, 1e-3);
  auto make = [&](double density, double cm, solver::Solver<Psm3>& s) {
    auto mat = glass();
    mat.density = density;
    const int m = s.dem().add_material(mat);
    s.dem().add_particle(Vec<double, 3>::Constant(6e-4), Vec<double, 3>::Zero(), 3e-4, m);
    s.settings.added_mass_coefficient = cm;
  };
  for (const double bad : {-0.5, std::nan("")}) {
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
    make(2500, bad, s);
    expect_error<InputError>([&] { s.initialize(); }, "added mass coefficient = ");
    expect_error<InputError>([&] { s.initialize(); }, "must be finite and >= 0");
  }
  {  // without virtual mass the message points to it
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
    make(500, 0, s);
    expect_error<InputError>([&] { s.initialize(); }, "set settings.added_mass_coefficient");
  }
  {  // with virtual mass: max(0.01, 1 − 2 C_m)
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
    make(5, 0.5, s);  // 0.005
    expect_error<InputError>([&] { s.initialize(); },
                             "density ratio rho_s/rho_f = 0.005, below the stable limit 0.01 of "
                             "the explicit coupling with virtual mass C_m = 0.5");
    s.dem().particles.mass[0] *= 200;  // 1.0
    EXPECT_NO_THROW(s.initialize());
  }
  {
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
    make(400, 0.25, s);  // 0.4 < 1 − 2 × 0.25
    expect_error<InputError>([&] { s.initialize(); },
                             "below the stable limit 0.5 of the explicit coupling with virtual "
                             "mass C_m = 0.25");
    s.settings.added_mass_coefficient = 0.5;
    EXPECT_NO_THROW(s.initialize());
  }
  {  // the DEM refuses a negative added inertia itself
    solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(0.8));
    make(2500, 0, s);
    expect_error<InputError>([&] { s.dem().particles.set_added_inertia(0, -1, 0); },
                             "added mass = -1 and added inertia = 0 must be finite and >= 0");
  }
}
}  // namespace

namespace {
// A Solver built from a physical Scene: the lattice is derived (units::Converter), the box snapped
// to whole cells, one box for the DEM and the fluid, periodicity taken from the faces.
TEST(Solver, SceneDerivesTheLattice) {
  lbdem::solver::Scene<3> sc;
  sc.size = {0.0205, 0.02, 0.04};
  sc.walls().periodic(1);
  sc.fluid = {970, 0.1};
  sc.diameter = 0.004, sc.cells_per_diameter = 8;
  sc.velocity = 0.05, sc.u_lattice = 0.05;
  lbdem::solver::Solver<lbdem::test::Psm3> s(sc);
  const double dx = 0.0005, dt = 0.05 * dx / 0.05;  // u_lattice dx / velocity
  EXPECT_DOUBLE_EQ(s.units().dx, dx);
  EXPECT_DOUBLE_EQ(s.units().dt, dt);
  EXPECT_DOUBLE_EQ(s.units().rho, 970);
  const double tau = 0.5 + 3 * (0.1 / 970) * dt / (dx * dx);
  EXPECT_NEAR(double(s.fluid().collision().tau()), tau, 1e-12);
  EXPECT_NEAR(s.converter().tau(), tau, 1e-12);
  // 0.0205 m is 41 cells: the box is snapped up to whole cells, the DEM box with it
  EXPECT_EQ(s.fluid().grid().size(0), 41);
  EXPECT_EQ(s.fluid().grid().size(1), 40);
  EXPECT_NEAR(double(s.dem().domain().hi[0]), 41 * dx, 1e-15);
  EXPECT_TRUE(s.dem().domain().periodic[1]);
  EXPECT_FALSE(s.dem().domain().periodic[0]);
  EXPECT_TRUE(s.fluid().domain().periodic(1));
  // the converter's guards apply: no time-step choice is an error
  lbdem::solver::Scene<3> none = sc;
  none.velocity = none.u_lattice = 0;
  EXPECT_THROW(lbdem::solver::Solver<lbdem::test::Psm3>{none}, lbdem::InputError);
  lbdem::solver::Scene<3> bad = sc;
  bad.size[2] = -1;
  EXPECT_THROW(lbdem::solver::Solver<lbdem::test::Psm3>{bad}, lbdem::InputError);
}
}  // namespace
