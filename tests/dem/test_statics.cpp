// Energy of an elastic gas, a settled pile at rest, packing generation and the contact view.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "../support/elastic_gas_energy.hpp"
#include "lbdem/dem.hpp"

namespace dem = lbdem::dem;
using V2 = lbdem::Vec<double, 2>;
using V3 = lbdem::Vec<double, 3>;
using lbdem::index_t;

namespace {
using lbdem_dem_test::gas_energy_error;
}  // namespace

namespace {
// One collision scene: bodies (position, velocity, mass) and an optional floor y = 0 (z = 0 in
// 3D), elastic frictionless law, Δt = t_c/50 (Hooke) or T_R/10 (Hertz, about 50 steps per
// contact here). Runs until the contacts have begun and all ended; returns |E/E0 − 1|. Without a
// floor the corrections must also keep the momentum: |ΔP| / Σ m|v| is checked to 1e-14.
template <int D, class Normal, class Integrator>
double collision_energy_error(const std::vector<std::array<double, 2 * D + 1>>& bodies,
                              bool floor) {
  using V = lbdem::Vec<double, D>;
  using law = dem::ContactLaw<Normal, dem::NoDamping, dem::NoTangential, dem::NoRolling>;
  dem::Domain<double, D> d;
  d.lo = V::Constant(-10), d.hi = V::Constant(10);
  d.lo[1] = -1;
  dem::System<dem::Model<double, D, law, Integrator>> s(d);
  dem::Material<double> m;
  m.stiffness = 1e4, m.youngs_modulus = 1e6, m.poisson_ratio = 0.3, m.restitution = 1;
  m.density = 1;
  const int id = s.add_material(m);
  if (floor) {
    dem::Wall<double, D> w;
    w.normal = V::Unit(1), w.material = id;
    s.add_wall(w);
  }
  for (const auto& b : bodies) {
    V x, v;
    for (int k = 0; k < D; ++k) x[k] = b[std::size_t(k)], v[k] = b[std::size_t(D + k)];
    s.add_particle(x, v, 0.5, id, b[2 * D]);
  }
  s.settings.warn_small_step = false;
  s.initialize();
  const auto lim = s.step_limits();
  const double dt = Normal::exponent != 1 ? lim.contact_time / 10 : lim.contact_time / 50;
  const double e0 = s.kinetic_energy();
  const auto momentum = [&] {
    V p = V::Zero();
    for (lbdem::index_t i = 0; i < s.particles.size(); ++i)
      p += s.particles.mass[std::size_t(i)] * s.particles.velocity(i);
    return p;
  };
  double scale = 0;
  for (lbdem::index_t i = 0; i < s.particles.size(); ++i)
    scale += s.particles.mass[std::size_t(i)] * s.particles.velocity(i).norm();
  const V p0 = momentum();
  bool touched = false;
  for (long k = 0; k < 200000; ++k) {
    s.step(dt);
    const bool now = s.contact_count() > 0;
    if (touched && !now) {
      if (!floor) {
        EXPECT_LT((momentum() - p0).norm(), 1e-14 * scale) << Integrator::name;
      }
      return std::abs(s.kinetic_energy() / e0 - 1);
    }
    touched = touched || now;
  }
  return 1;  // never finished: fails every tolerance
}
}  // namespace

// The shadow-energy correction (integrator.hpp; derivation and 1D/2D model in
// scripts/dem/verlet_contact_onset.py): kick-drift-kick changes H~ = T + V − Δt²/8 Σ|F|²/m by
// exactly the trapezoid-rule error of each contact's work over the drift, ½ k δ_n δ_{n+1} at a
// Hooke onset and −½ k δ_m δ_{m+1} at an exit in 1D. Removing it with a normal impulse per
// contact step makes the energy after a collision exact to round-off: head-on and oblique
// pairs of unequal mass, a floor, three bodies with different normals, 2D Hooke and 3D Hertz.
// ShadowOnsetVerlet (onset and exit steps only) is exact for binary collisions only. Plain
// velocity Verlet errs by 1e-5 .. 1e-3 in the same scenes, so 1e-11 catches a wrong correction.
TEST(DemStatics, ShadowCorrectedCollisionsConserveEnergy) {
  using Plain = dem::VelocityVerlet;
  using Onset = dem::ShadowOnsetVerlet;
  using Every = dem::ShadowCorrectedVerlet;
  using B2 = std::vector<std::array<double, 5>>;
  using B3 = std::vector<std::array<double, 7>>;
  double plain = 1, every = 0, onset = 0;       // smallest plain error, largest corrected ones
  for (const double ph : {0.13, 0.58, 0.91}) {  // phase of the contact onset within a step
    const double g = 0.004 * ph;
    const B2 head_on = {{-0.6 - g, 0, 1, 0, 1}, {0.6, 0, -0.4, 0, 2.5}};
    const B2 oblique = {{-0.6 - g, 0.55, 1, 0, 1}, {0.6, 0, -0.3, 0.1, 2}};
    const B2 on_floor = {{0, 0.52 + g, 0.3, -1, 1}};
    const B2 three = {{-1.0 - g, 0.25, 1, 0, 1}, {0, 0, 0, 0, 1.5}, {1.0, -0.2, -0.8, 0, 1}};
    for (const auto& sc : {head_on, oblique, on_floor, three}) {
      const bool floor = sc.size() == 1;
      const double e = collision_energy_error<2, dem::Hooke, Every>(sc, floor);
      EXPECT_LT(e, 1e-11) << "2D Hooke, " << sc.size() << " bodies, phase " << ph;
      every = std::max(every, e);
      plain = std::min(plain, collision_energy_error<2, dem::Hooke, Plain>(sc, floor));
      if (sc.size() < 3) {
        const double o = collision_energy_error<2, dem::Hooke, Onset>(sc, floor);
        EXPECT_LT(o, sc == oblique ? 1e-10 : 1e-11)
            << "onset/exit only, " << sc.size() << " bodies, phase " << ph;
        onset = std::max(onset, o);
      }
    }
    const B3 pair3 = {{-0.6 - g, 0.3, 0.2, 1, 0, 0, 1}, {0.6, 0, 0, -0.5, 0, 0.1, 2}};
    const B3 three3 = {
        {-1.0 - g, 0.2, 0.1, 1, 0, 0, 1}, {0, 0, 0, 0, 0, 0, 1}, {1.0, -0.2, 0.15, -0.8, 0, 0, 1}};
    for (const auto& sc : {pair3, three3}) {
      const double e = collision_energy_error<3, dem::Hertz, Every>(sc, false);
      EXPECT_LT(e, 1e-11) << "3D Hertz, " << sc.size() << " bodies, phase " << ph;
      every = std::max(every, e);
      plain = std::min(plain, collision_energy_error<3, dem::Hertz, Plain>(sc, false));
    }
  }
  std::printf(
      "one collision, |E/E0 - 1|: plain >= %.2e, onset/exit-corrected (binary) <= %.2e, "
      "shadow-corrected <= %.2e\n",
      plain, onset, every);
  EXPECT_GT(plain, 1e-6);
}

// Velocity Verlet on the piecewise-linear Hooke force: each collision leaves an energy error of
// order (ω Δt)² of the pair's energy with a random sign (the contact begins at a random phase
// of a step), so the total error random-walks and converges as Δt². Measured over 1e3
// collisions per particle (dem_validation): 2.6e-3 (t_c/50), 3.5e-4 (t_c/100), 1.7e-4
// (t_c/200); 1e-6 would need about t_c/2000 (docs/validation-dem.md). CI: 100 collisions.
TEST(DemStatics, ElasticGasEnergyErrorIsSecondOrder) {
  const double e50 = gas_energy_error(50, 100);
  const double e100 = gas_energy_error(100, 100);
  EXPECT_LT(e50, 2e-3);
  EXPECT_GT(e50 / e100, 2.5) << e50 << " " << e100;  // second order (4 ideally; random phases)
}

// The same gas with the shadow correction in every contact step (integrator.hpp) keeps its
// energy to round-off: 3.8e-13 over 100 collisions per particle at t_c/50 (plain Verlet: 2.5e-4;
// the 1e3-collision run against the 1e-6 is DemValidation.ElasticGasShadowCorrected).
// Correcting only the onset and exit steps leaves the multi-body remainder (4e-6 here).
TEST(DemStatics, ElasticGasShadowCorrectedEnergyIsExact) {
  const double every = gas_energy_error<dem::ShadowCorrectedVerlet>(50, 100);
  const double onset = gas_energy_error<dem::ShadowOnsetVerlet>(50, 100);
  const double plain = gas_energy_error(50, 100);
  std::printf("gas, 100 collisions/particle at t_c/50: plain %.2e, onset/exit %.2e, every %.2e\n",
              plain, onset, every);
  EXPECT_LT(every, 1e-10);
  EXPECT_LT(onset, 0.1 * plain) << onset;
}

namespace {
// A 2D pile of polydisperse disks (77 for the 0.1 x 0.15 m fill) on a floor, periodic in x.
template <class Sys>
void build_pile(Sys& s, double mu, double width, double height) {
  auto m = dem::Material<double>{};
  m.stiffness = 1e6, m.density = 2500, m.restitution = 0.3, m.friction = mu;
  m.tangential_damping_ratio = 1.0;
  // a little rolling resistance (used by laws with SDSRolling) stops free-rolling rattlers
  m.rolling_friction = 0.01, m.rolling_stiffness_ratio = 0.5, m.rolling_damping_ratio = 1.0;
  const int id = s.add_material(m);
  dem::Wall<double, 2> floor;
  floor.normal = V2(0, 1), floor.material = id;
  s.add_wall(floor);
  dem::LatticeFill<double, 2> f;
  f.lo = V2(0, 0), f.hi = V2(width, height);
  f.radius = 0.005, f.polydispersity = 0.2, f.spacing = 1.05, f.jitter = 0.5, f.material = id;
  dem::fill_lattice(s, f);
  s.gravity = V2(0, -9.81);
}
}  // namespace

// Floor force averaged over `steps` (momentum balance: the average equals the weight up to the
// change of total momentum over the window, which vanishes at rest).
template <class Sys>
double mean_floor_force(Sys& s, double dt, int steps) {
  double f = 0;
  for (int k = 0; k < steps; ++k) s.step(dt), f += s.wall_force(0)[1];
  return f / steps;
}

// At rest, the floor carries the weight: the floor force equals Σ (m − ρ_f V) g to 1e-6, and the
// kinetic energy decays below 1e-20 of Σ m g d (paper law plus SDS rolling resistance, which
// stops the free rolling of rattlers on the floor: without it one rolling disk keeps ~1e-13).
// Buoyancy reduces the floor load exactly.
TEST(DemStatics, SettledPileFloorForceEqualsWeight) {
  dem::Domain<double, 2> d;
  d.lo = V2(0, 0), d.hi = V2(0.1, 0.3), d.periodic = {true, false};
  using law =
      dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory, dem::SDSRolling>;
  dem::System<dem::Model<double, 2, law>> s(d);
  build_pile(s, 0.5, 0.1, 0.15);
  double weight = 0, mgd = 0;
  for (index_t i = 0; i < s.particles.size(); ++i) {
    weight += s.particles.mass[size_t(i)] * 9.81;
    mgd += s.particles.mass[size_t(i)] * 9.81 * 0.01;
  }
  const double dt = s.step_limits().contact_time / 25;
  s.settings.warn_small_step = false;
  const long steps = dem::settle(s, dt, 1e-20 * mgd / double(s.particles.size()), 200000);
  EXPECT_LT(steps, 200000);
  EXPECT_LT(s.kinetic_energy(), 1e-20 * mgd);
  EXPECT_NEAR(s.wall_force(0)[1], -weight, 1e-6 * weight);
  const double mean_f = mean_floor_force(s, dt, 2000);
  std::printf(
      "settled pile: KE/(sum m g d) = %.2e, floor force/weight - 1 = %.2e (instant), %.2e "
      "(mean of 2000 steps)\n",
      s.kinetic_energy() / mgd, -s.wall_force(0)[1] / weight - 1, -mean_f / weight - 1);
  EXPECT_NEAR(mean_f, -weight, 1e-6 * weight);
  // contact view: wall records carry the same force; pair records are consistent geometry
  dem::ContactView<double, 2> view;
  s.export_contacts(view);
  double fw = 0;
  for (index_t c = 0; c < view.size(); ++c) {
    const auto k = size_t(c);
    if (view.wall[k] == 0) fw += view.f_normal[k][1] + view.f_tangential[k][1];
    if (view.j[k] >= 0) {
      V2 dx = s.particles.position(view.i[k]) - s.particles.position(view.j[k]);
      dx[0] -= 0.1 * std::nearbyint(dx[0] / 0.1);
      EXPECT_NEAR((view.branch_j[k] - view.branch_i[k] - dx).norm(), 0, 1e-12);
      EXPECT_NEAR(view.branch_i[k].norm(),
                  s.particles.radius[size_t(view.i[k])] - view.overlap[k] / 2, 1e-12);
      EXPECT_NEAR(view.f_normal[k].dot(view.normal[k]), view.f_normal[k].norm(), 1e-12);
      EXPECT_LT(view.f_tangential[k].norm(), 0.5 * view.f_normal[k].norm() * (1 + 1e-9));
    }
  }
  EXPECT_NEAR(fw, -s.wall_force(0)[1], 1e-12 * weight);
  // buoyancy: the same pile in a fluid of density 1000 loads the floor by (ρ_s − ρ_f)/ρ_s.
  s.fluid_density = 1000;
  dem::settle(s, dt, 1e-20 * mgd / double(s.particles.size()), 200000);
  EXPECT_NEAR(s.wall_force(0)[1], -weight * 1500.0 / 2500.0, 1e-6 * weight);
  EXPECT_NEAR(mean_floor_force(s, dt, 2000), -weight * 1500.0 / 2500.0, 1e-6 * weight);
}

// Packing generation: frictionless settling is denser than settling with high friction.
// 2D bidisperse-ish disks (polydispersity 0.2): dense ≈ 0.82-0.86, loose ≈ 0.75-0.82
// (area fractions of random disk packings, e.g. Zhang & Makse / Silbert 2010 for 2D).
TEST(DemStatics, PackingDenseVersusLoose) {
  auto packing = [](double mu) {
    dem::Domain<double, 2> d;
    d.lo = V2(0, 0), d.hi = V2(0.15, 0.5), d.periodic = {true, false};
    dem::System<dem::Model<double, 2, dem::PaperLaw>> s(d);
    build_pile(s, mu, 0.15, 0.25);
    s.settings.warn_small_step = false;
    const double dt = s.step_limits().contact_time / 25;
    dem::settle(s, dt, 1e-9, 300000);
    double top = 0;
    for (index_t i = 0; i < s.particles.size(); ++i)
      top = std::max(top, s.particles.position(i)[1]);
    // measure between 3 d above the floor and 3 d below the surface
    return dem::solid_fraction(s, V2(0, 0.03), V2(0.15, top - 0.03));
  };
  const double dense = packing(0.0), loose = packing(1.0);
  std::printf("solid fraction: dense (mu = 0) %.4f, loose (mu = 1) %.4f\n", dense, loose);
  EXPECT_GT(dense, 0.80) << dense;
  EXPECT_LT(dense, 0.88) << dense;
  EXPECT_LT(loose, dense - 0.02) << loose << " vs " << dense;
  EXPECT_GT(loose, 0.70) << loose;
}

// solid_fraction() measures a known volume: one sphere inside a box, and a periodic image.
TEST(DemStatics, SolidFractionOfKnownGeometry) {
  dem::Domain<double, 3> d;
  d.lo = V3::Zero(), d.hi = V3::Constant(1), d.periodic = {true, false, false};
  dem::System<dem::Model<double, 3, dem::PaperLaw>> s(d);
  dem::Material<double> m;
  m.stiffness = 1;
  s.add_material(m);
  s.add_particle(V3(0.02, 0.5, 0.5), V3::Zero(), 0.1, 0);  // straddles x = 0: half wraps to x = 1
  const double v = 4.0 / 3 * std::numbers::pi * 1e-3;
  EXPECT_NEAR(dem::solid_fraction(s, V3(0, 0.3, 0.3), V3(1, 0.7, 0.7), 16), v / 0.16,
              0.01 * v / 0.16);
  EXPECT_NEAR(dem::solid_fraction(s, V3(0.5, 0.3, 0.3), V3(1, 0.7, 0.7), 16),
              (v / 2 - std::numbers::pi * (0.1 * 0.1 * 0.02 - 0.02 * 0.02 * 0.02 / 3)) / 0.08,
              0.02 * v / 0.16);
}
