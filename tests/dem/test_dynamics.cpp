// Integrator, history, parallel determinism, energy and statics.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "lbdem/core/parallel.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/scenes/column_collapse.hpp"

namespace dem = lbdem::dem;
using V2 = lbdem::Vec<double, 2>;
using V3 = lbdem::Vec<double, 3>;
using lbdem::index_t;

namespace {
dem::Material<double> grain(double k, double e, double mu) {
  dem::Material<double> m;
  m.stiffness = k, m.density = 2500, m.restitution = e, m.friction = mu;
  return m;
}
}  // namespace

// Velocity Verlet is exact for a constant force: x = x0 + v0 t + F t² / 2m, over sub-steps with
// the external (e.g. hydrodynamic) force held fixed; buoyancy −ρ_f V g is added to gravity.
TEST(DemDynamics, ConstantExternalForceAndBuoyancyAreExact) {
  dem::Domain<double, 3> d;
  d.lo = V3::Constant(-10), d.hi = V3::Constant(10);
  dem::System<dem::Model<double, 3, dem::PaperLaw>> s(d);
  const int m = s.add_material(grain(1e4, 0.5, 0.3));
  s.add_particle(V3::Zero(), V3(1, 0, 0), 0.01, m);
  s.gravity = V3(0, 0, -9.81);
  s.fluid_density = 1000;
  s.particles.set_external_force(0, V3(0, 2e-3, 0));
  const double mass = s.particles.mass[0], vol = s.particles.volume(0);
  s.run(1e-3, 1000);
  const double t = 1.0;
  const V3 x = s.particles.position(0);
  EXPECT_NEAR(x[0], 1.0 * t, 1e-12);
  EXPECT_NEAR(x[1], 0.5 * 2e-3 / mass * t * t, 1e-9);
  EXPECT_NEAR(x[2], -0.5 * 9.81 * (mass - 1000 * vol) / mass * t * t, 1e-9);
}

// Contact history is keyed by the pair and survives list rebuilds: a run that rebuilds the
// Verlet list every few steps (tiny skin) equals one that never rebuilds (huge skin).
TEST(DemDynamics, HistorySurvivesListRebuilds) {
  auto run = [](double skin) {
    dem::Domain<double, 2> d;
    d.lo = V2(0, 0), d.hi = V2(0.2, 0.2);
    d.periodic = {true, false};
    dem::System<dem::Model<double, 2, dem::PaperLaw>> s(d);
    const int m = s.add_material(grain(1e6, 0.5, 0.5));
    dem::Wall<double, 2> floor;
    floor.normal = V2(0, 1);
    floor.material = m;
    s.add_wall(floor);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 63; ++i) {
      const V2 x(0.011 + 0.022 * (i % 9), 0.011 + 0.022 * (i / 9));
      s.add_particle(x, V2(0.3 * u(rng), 0.3 * u(rng)), 0.01 * (1 + 0.05 * u(rng)), m);
    }
    s.gravity = V2(0, -9.81);
    s.settings.skin = skin;
    s.run(2e-5, 3000);
    return s;
  };
  const auto a = run(1e-5);
  const auto b = run(0.07);
  EXPECT_GT(a.neighbors().builds(), 50);
  EXPECT_EQ(b.neighbors().builds(), 1);
  for (index_t i = 0; i < a.particles.size(); ++i) {
    EXPECT_NEAR((a.particles.position(i) - b.particles.position(i)).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR(a.particles.omega(i)[0], b.particles.omega(i)[0], 1e-8) << i;
  }
}

// Results do not depend on the number of threads: every force path sums each particle's forces
// in the same order (block sweep for lattice order, two-pass gather for a shuffled order).
static void expect_thread_independent(bool shuffled) {
  auto run = [shuffled](int threads) {
    dem::Domain<double, 3> d;
    d.lo = V3::Zero(), d.hi = V3(0.3, 0.3, 0.6);
    d.periodic = {true, true, false};
    dem::System<dem::Model<double, 3, dem::PaperLaw>> s(d);
    const int m = s.add_material(grain(1e3, 0.5, 0.5));
    dem::Wall<double, 3> floor;
    floor.normal = V3::UnitZ(), floor.material = m;
    s.add_wall(floor);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<int> order(2200);
    for (int k = 0; k < 2200; ++k) order[std::size_t(k)] = k;
    // shuffled: the list's index bandwidth is about N, so several threads take the two-pass
    // gather instead of the block sweep
    if (shuffled) std::shuffle(order.begin(), order.end(), std::mt19937(5));
    for (const int k : order) {
      const V3 x(0.01 + 0.0202 * (k % 14), 0.01 + 0.0202 * ((k / 14) % 14),
                 0.01 + 0.0202 * (k / 196));
      s.add_particle(x, V3(u(rng), u(rng), u(rng)) * 0.2, 0.01, m);
    }
    s.gravity = V3(0, 0, -9.81);
#if defined(_OPENMP)
    omp_set_num_threads(threads);
#else
    (void)threads;
#endif
    s.run(5e-5, 60);
    return s;
  };
  const int before = lbdem::thread_count();
  const auto a = run(1);
  const auto b = run(2);
#if defined(_OPENMP)
  omp_set_num_threads(before);
#endif
  for (index_t i = 0; i < a.particles.size(); ++i)
    ASSERT_EQ(a.particles.position(i), b.particles.position(i)) << i;
}
TEST(DemDynamics, ThreadCountDoesNotChangeResults) { expect_thread_independent(false); }
TEST(DemDynamics, ThreadCountDoesNotChangeResultsShuffled) { expect_thread_independent(true); }

// A lifted gate releases a particle pressed against it when its bottom edge passes the contact
// point: at t = (z_contact − z_edge) / u.
TEST(DemDynamics, LiftedGateReleasesAtTheRightTime) {
  dem::Domain<double, 3> d;
  d.lo = V3::Constant(-1), d.hi = V3::Constant(1);
  dem::System<dem::Model<double, 3, dem::PaperLaw>> s(d);
  const int m = s.add_material(grain(1e4, 0.5, 0.0));
  dem::Wall<double, 3> gate;
  gate.point = V3(0.01, 0, -0.05);  // bottom edge at z = -0.05
  gate.normal = V3(-1, 0, 0);       // holds particles on its −x side
  gate.edge = V3(0, 0, 1);          // acts only above its bottom edge
  gate.velocity = V3(0, 0, 0.5);    // lifted at 0.5 m/s
  gate.material = m;
  const int g = s.add_wall(gate);
  s.add_particle(V3(0, 0, 0), V3::Zero(), 0.01, m);
  s.particles.set_external_force(0, V3(1e-2, 0, 0));
  const double dt = 1e-5;
  double released = -1;
  for (int k = 0; k < 30000 && released < 0; ++k) {
    s.step(dt);
    if (s.particles.position(0)[0] > 0.001) released = s.time();
  }
  EXPECT_NEAR(s.wall(g).point[2], -0.05 + 0.5 * s.time(), 1e-12);
  // contact point at z = 0: the edge reaches it after 0.1 s; the particle then needs
  // √(2 · 0.001 m / a) to move 1 mm (a = F/m), plus its small elastic overlap.
  const double a = 1e-2 / s.particles.mass[0];
  EXPECT_NEAR(released, 0.1 + std::sqrt(2 * 0.001 / a), 2e-4);
  // removed at once: no contact, at once
  dem::System<dem::Model<double, 3, dem::PaperLaw>> s2(d);
  const int m2 = s2.add_material(grain(1e4, 0.5, 0.0));
  gate.velocity.setZero(), gate.edge.setZero(), gate.material = m2;
  const int g2 = s2.add_wall(gate);
  s2.add_particle(V3(0, 0, 0), V3::Zero(), 0.01, m2);
  s2.particles.set_external_force(0, V3(1e-2, 0, 0));
  s2.run(dt, 1000);
  EXPECT_LT(s2.particles.position(0)[0], 1e-5);  // held (elastic overlap only)
  s2.remove_wall(g2);
  s2.run(dt, 1000);
  EXPECT_NEAR(s2.particles.velocity(0)[0], a * 0.01, 0.05 * a * 0.01);
}

// SDS rolling resistance in the slider regime: a sphere rolling on a plane decelerates at
// a = μ_r g / (1 + I/(m R²)) = μ_r g / 1.4 (torque μ_r F_n R opposing the rolling).
TEST(DemDynamics, SdsRollingResistanceDecelerates) {
  using law =
      dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory, dem::SDSRolling>;
  dem::Domain<double, 3> d;
  d.lo = V3::Constant(-1), d.hi = V3::Constant(1);
  dem::System<dem::Model<double, 3, law>> s(d);
  auto mat = grain(1e5, 0.3, 0.5);
  mat.rolling_friction = 0.05, mat.rolling_stiffness_ratio = 1.0, mat.rolling_damping_ratio = 1.0;
  mat.tangential_damping_ratio = 1.0;
  const int m = s.add_material(mat);
  dem::Wall<double, 3> floor;
  floor.normal = V3::UnitZ(), floor.material = m;
  s.add_wall(floor);
  const double R = 0.01;
  s.gravity = V3(0, 0, -9.81);
  const double delta =
      s.particles.size() == 0 ? 2500 * 4.0 / 3 * std::numbers::pi * R * R * R * 9.81 / 1e5 : 0;
  s.add_particle(V3(-0.5, 0, R - delta), V3(1.0, 0, 0), R, m);
  s.particles.set_omega(0, V3(0, 1.0 / R, 0));
  const double dt = 2e-6;
  s.run(dt, 20000);  // let the rolling spring reach the slider
  const double v1 = s.particles.velocity(0)[0], t1 = s.time();
  s.run(dt, 50000);
  const double v2 = s.particles.velocity(0)[0], t2 = s.time();
  EXPECT_NEAR((v1 - v2) / (t2 - t1), 0.05 * 9.81 / 1.4, 0.02 * 0.05 * 9.81 / 1.4);
  EXPECT_NEAR(s.particles.omega(0)[1] * R, v2, 1e-3 * v2);  // still rolling without slip
}

// A fixed grain is a wall to its partner: a sphere hitting a fixed sphere of its own size
// rebounds with the prescribed e and stays in contact t_c = π / (ω0 √(1−ζ²)), ω0 = √(k/m), with
// m (not m/2) the effective mass; the fixed grain does not move although it is pushed and
// weighs. Shuffled order (fixed grain second, then first) checks both sides of a pair.
TEST(DemDynamics, FixedGrainIsAWallToItsPartner) {
  for (const bool fixed_first : {true, false}) {
    dem::Domain<double, 3> d;
    d.lo = V3::Constant(-1), d.hi = V3::Constant(1);
    dem::System<dem::Model<double, 3, dem::PaperLaw>> s(d);
    const double k = 1e4, e = 0.5, R = 0.01, v0 = 0.1;
    const int m = s.add_material(grain(k, e, 0.3));
    const V3 xf(0, 0, 0), xm(-2.2 * R, 0, 0);
    const index_t f = fixed_first ? s.add_particle(xf, V3::Zero(), R, m) : 1;
    const index_t g = s.add_particle(xm, V3(v0, 0, 0), R, m);
    if (!fixed_first) s.add_particle(xf, V3::Zero(), R, m);
    s.particles.fix(f);
    const double mass = s.particles.mass[std::size_t(g)];
    // the fixed grain weighs but stays put; the moving one is held against gravity
    s.gravity = V3(0, -9.81, 0);
    s.particles.set_external_force(g, V3(0, 9.81 * mass, 0));
    EXPECT_TRUE(s.particles.fixed(f));
    EXPECT_FALSE(s.particles.fixed(g));
    const double zeta = dem::damping_ratio_from_restitution(e);
    const double tc = dem::hooke_contact_time(k, zeta, mass);
    const double dt = tc / 2000;
    double t_in = -1, t_out = -1;
    for (long n = 0; n < 200000 && t_out < 0; ++n) {
      s.step(dt);
      const bool touching = s.contact_count() > 0;
      if (touching && t_in < 0) t_in = s.time();
      if (!touching && t_in >= 0) t_out = s.time();
    }
    ASSERT_GT(t_out, 0);
    EXPECT_NEAR(t_out - t_in, tc, 0.01 * tc);
    EXPECT_NEAR(-s.particles.velocity(g)[0] / v0, e, 0.01 * e);
    EXPECT_EQ(s.particles.position(f), xf);
    EXPECT_EQ(s.particles.velocity(f), V3::Zero());
    EXPECT_EQ(s.particles.omega(f), V3::Zero());
  }
}

TEST(DemDynamics, FixingNamesTheParticle) {
  dem::Domain<double, 2> d;
  d.lo = V2::Constant(-1), d.hi = V2::Constant(1);
  dem::System<dem::Model<double, 2, dem::PaperLaw>> s(d);
  const int m = s.add_material(grain(1e4, 0.5, 0.3));
  s.add_particle(V2::Zero(), V2(1, 0), 0.01, m);
  try {
    s.particles.fix(3);
    ADD_FAILURE() << "no error";
  } catch (const lbdem::InputError& err) {
    EXPECT_NE(std::string(err.what()).find("particle 3 is not in [0, 1)"), std::string::npos);
  }
  s.particles.fix(0);
  EXPECT_EQ(s.particles.velocity(0), V2::Zero());
  try {
    s.particles.set_added_inertia(0, 1.0, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const lbdem::InputError& err) {
    EXPECT_NE(std::string(err.what()).find("particle 0 is fixed"), std::string::npos);
  }
}

// The scene's rough base: a row of fixed grains over the whole tank, split at the gate; nothing of
// the column falls between them (a grain of radius ≥ 0.45 d resting on two base disks 1.0001 d
// apart has its centre ≥ 1.3 d above the floor), the column stands below base + H_i, and the
// front ignores the base (it is the column's edge, not the tank's end).
TEST(DemDynamics, CollapseRoughBaseHoldsTheColumn) {
  dem::ColumnCollapse<double> c;
  c.column_length = 0.015, c.aspect_ratio = 1, c.tank_length = 0.03, c.rough_base = true;
  dem::System<dem::Model<double, 2, dem::PaperLaw>> s(dem::collapse_domain<double, 2>(c));
  s.settings.warn_small_step = false;
  dem::build_column(s, c);
  const double d = c.diameter;
  const index_t expect_fixed =
      index_t(std::floor(c.column_length / (1.0001 * d))) +
      index_t(std::floor((c.tank_length - c.column_length) / (1.0001 * d)));
  index_t fixed = 0;
  double lowest = 1, top = 0;
  for (index_t i = 0; i < s.particles.size(); ++i) {
    const auto p = s.particles.position(i);
    if (s.particles.fixed(i)) {
      ++fixed;
      EXPECT_DOUBLE_EQ(p[1], d / 2);
      continue;
    }
    lowest = std::min(lowest, p[1]);
    top = std::max(top, p[1] + s.particles.radius[std::size_t(i)]);
  }
  EXPECT_EQ(fixed, expect_fixed);
  EXPECT_GT(s.particles.size() - fixed, 10);
  EXPECT_GT(lowest, 1.3 * d);
  EXPECT_LE(top, c.base_level() + c.column_height());
  const auto [front, height] = dem::front_and_height(s, c);
  EXPECT_LE(front, c.column_length + 0.03 * d);  // elastic overlap with the gate only
  EXPECT_GT(front, c.column_length - 0.2 * d);
  EXPECT_NEAR(height, top - c.base_level(), 1e-12);
}

// The 3D scene with side walls: a channel of width W (no periodic axis), every grain inside it;
// settled again with friction after the trim, the walls hold the column's weight: the vertical
// forces on the walls (floor, and friction on the side, back and gate walls) sum to Σ m g, and
// the side walls carry a part of it by friction (here downwards: the trimmed column relaxes
// upwards against them), which a periodic slab cannot.
TEST(DemDynamics, CollapseSideWallsFormAChannel) {
  dem::ColumnCollapse<double> c;
  c.column_length = 0.0092, c.aspect_ratio = 1.5, c.tank_length = 0.015, c.slab_width = 3;
  c.side_walls = true, c.packing_friction = 0.5, c.friction = 0.5;
  c.overlap = 0.01, c.settle_ke = 1e-6;  // soft grains and an early stop: a short test
  dem::System<dem::Model<double, 3, dem::PaperLaw>> s(dem::collapse_domain<double, 3>(c));
  s.settings.warn_small_step = false;
  EXPECT_FALSE(s.domain().periodic[1]);
  const auto w = dem::build_column(s, c);
  ASSERT_GE(w.side_lo, 0);
  ASSERT_GE(w.side_hi, 0);
  const double width = s.domain().hi[1];
  double weight = 0;
  for (index_t i = 0; i < s.particles.size(); ++i) {
    const double y = s.particles.position(i)[1], r = s.particles.radius[std::size_t(i)];
    EXPECT_GT(y, 0.9 * r);
    EXPECT_LT(y, width - 0.9 * r);
    weight += s.particles.mass[std::size_t(i)] * c.gravity;
  }
  const double dt = s.step_limits().contact_time / c.steps_per_contact;
  dem::settle(s, dt, 1e-9 * weight * c.diameter / double(s.particles.size()), 200000);
  double fz = 0;
  for (int k = 0; k < s.wall_count(); ++k) fz -= s.wall_force(k)[2];
  const double side = -s.wall_force(w.side_lo)[2] - s.wall_force(w.side_hi)[2];
  EXPECT_NEAR(fz, weight, 1e-3 * weight);
  EXPECT_GT(std::abs(side), 0.01 * weight);
  std::printf("grains %ld, side walls carry %.3f of the weight\n", long(s.particles.size()),
              side / weight);
}

// A fill that trips the overlap guard while it settles (rough base, radii ±20 %, e = 0.1: the
// first row falls into the dips between base grains with the stack behind it, and overlaps a base
// grain by 0.1005 R) is deposited again from the lattice with gravity ramped up, and settles; a
// fill that settles at once is not touched (no warning, same packing as before the retry
// existed). The overlap guard stays at its limit throughout.
TEST(DemDynamics, CollapseDepositionRetriesWithAGravityRamp) {
  using law =
      dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory, dem::SDSRolling>;
  const auto deposit = [](unsigned seed, std::vector<std::string>& warnings) {
    dem::ColumnCollapse<double> c;
    c.column_length = 0.03, c.aspect_ratio = 0.5, c.tank_length = 0.045, c.rough_base = true;
    c.friction = 0.5, c.restitution = 0.1, c.polydispersity = 0.2, c.seed = seed;
    dem::System<dem::Model<double, 2, law>> s(dem::collapse_domain<double, 2>(c));
    s.settings.warn_small_step = false;
    const auto previous =
        lbdem::set_warning_handler([&warnings](const std::string& m) { warnings.push_back(m); });
    try {
      dem::build_column(s, c);
    } catch (...) {
      lbdem::set_warning_handler(previous);
      throw;
    }
    lbdem::set_warning_handler(previous);
    double worst = 0;  // the largest overlap / smaller radius of the settled column
    for (index_t i = 0; i < s.particles.size(); ++i)
      for (index_t j = i + 1; j < s.particles.size(); ++j) {
        const double gap = (s.particles.position(i) - s.particles.position(j)).norm() -
                           s.particles.radius[std::size_t(i)] - s.particles.radius[std::size_t(j)];
        worst = std::max(worst, -gap / std::min(s.particles.radius[std::size_t(i)],
                                                s.particles.radius[std::size_t(j)]));
      }
    return std::pair{worst, s.particles.size()};
  };
  std::vector<std::string> tripped, clean;
  const auto [overlap, grains] = deposit(3, tripped);
  ASSERT_EQ(tripped.size(), 1u);
  EXPECT_NE(tripped[0].find("overlap guard"), std::string::npos) << tripped[0];
  // settled: the static overlap is 0.5 % of d at the base, up to 2.5 % of R for the smallest grains
  EXPECT_LT(overlap, 0.03);
  EXPECT_GT(grains, 13 + 40);  // 13 fixed base grains and a column of about 48
  deposit(1, clean);
  EXPECT_TRUE(clean.empty());
}
