// Solver<Model>: composition (a dry model holds no lattice, a fluid-only model no particles),
// the physics of each variant in closed form, momentum conservation of the coupled step, the
// guards.
#include "lbdem/solver.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lbdem/lbm.hpp"

namespace {
using namespace lbdem;
using lattice::D2Q9;
using lattice::D3Q19;

using Dry = solver::DryModel<double, 3, dem::paper_law>;
using Wet2 = solver::FluidModel<double, D2Q9, lbm::BGK<D2Q9, double>>;
using Psm3 = solver::Model<
    double, D3Q19, lbm::BGK<D3Q19, double>, lbm::AA, dem::paper_law,
    coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski>>;

template <class E, class F>
void expect_error(F&& f, const std::string& text) {
  try {
    f();
    FAIL() << "expected an error containing \"" << text << "\"";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

dem::Material<double> glass() {
  dem::Material<double> m;
  m.density = 2500;
  m.stiffness = 1.0;  // soft: t_c ~ 0.7 ms, a few DEM sub-steps per LBM step
  m.restitution = 0.5;
  return m;
}

TEST(Solver, DryModelHoldsNoLattice) {
  using S = solver::Solver<Dry>;
  static_assert(!S::has_fluid && S::has_particles && !S::coupled);
  static_assert(std::is_same_v<S::fluid_type, solver::detail::Empty>);
  static_assert(!solver::Solver<Wet2>::has_particles && solver::Solver<Wet2>::has_fluid);
  static_assert(solver::Solver<Psm3>::coupled);
  // No population storage, no fluid object: the solver is the DEM system plus a few scalars and
  // (empty) staging vectors.
  EXPECT_LE(sizeof(S), sizeof(S::dem_type) + 256) << "sizeof(Solver<Dry>) = " << sizeof(S);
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
  solver::Solver<Wet2> s(d, u, lbm::BGK<D2Q9, double>(0.8));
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
TEST(Solver, CoupledMomentumBalance) {
  const double dx = 1e-4, nu = 1e-6, tau = 0.65;
  const double dt = (tau - 0.5) / 3 * dx * dx / nu;
  auto b = periodic_box(16, dx, dt);
  solver::Solver<Psm3> s(b.dem, b.fluid, b.units, lbm::BGK<D3Q19, double>(tau));
  const int m = s.dem().add_material(glass());
  s.dem().add_particle(Vec<double, 3>(4.2e-4, 5.1e-4, 6.3e-4), Vec<double, 3>(1e-3, 0, -2e-3),
                       2.6e-4, m);
  s.dem().add_particle(Vec<double, 3>(1.2e-3, 1.1e-3, 1.0e-3), Vec<double, 3>(-1e-3, 1e-3, 0),
                       2.1e-4, m);
  s.dem().particles.set_omega(0, Vec<double, 3>(3, -2, 1));
  s.gravity = Vec<double, 3>(0, 0, -2.0);
  s.settings.min_cells_per_diameter = 4;  // small on purpose: exchange, not accuracy

  auto total = [&] {
    Vec<double, 3> p = Vec<double, 3>::Zero();
    for (const auto& r : s.fluid().runs())
      for (index_t c = r.begin; c < r.end; ++c) {
        double f[D3Q19::Q];
        s.fluid().populations(c, f);
        for (int i = 0; i < D3Q19::Q; ++i)
          for (int a = 0; a < 3; ++a) p[a] += f[i] * D3Q19::c[i][a];
      }
    p *= b.units.rho * std::pow(dx, 4) / dt;
    const auto& P = s.dem().particles;
    for (index_t i = 0; i < P.size(); ++i) p += P.mass[std::size_t(i)] * P.velocity(i);
    return p;
  };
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

}  // namespace
