// The slots added with the LAMMPS laws (dem/contact/*.hpp): mixing rules and bad input, and the
// SDS twisting slot against the analytic spin-down and torsional oscillation of a sphere on a
// floor (Marshall 2009; LAMMPS pair granular `twisting sds`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "lbdem/dem.hpp"

namespace dem = lbdem::dem;
using V3 = lbdem::Vec<double, 3>;

namespace {
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

using Twisting = dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::NoTangential,
                                 dem::NoRolling, dem::SDSTwisting>;

/// A sphere resting on a floor (at its static overlap) with spin ω0 about the vertical; returns
/// the system after `t` seconds.
dem::System<dem::Model<double, 3, Twisting>> spin_on_floor(double omega0, double k_tw, double mu_tw,
                                                           double t) {
  dem::MaterialOf<Twisting, double> m;
  m.density = 2500, m.normal.stiffness = 1e4, m.damping.restitution = 0.3;
  m.twisting.stiffness = k_tw, m.twisting.friction = mu_tw;
  dem::Domain<double, 3> box;
  box.lo = V3(-1, -1, 0), box.hi = V3(1, 1, 1);
  dem::System<dem::Model<double, 3, Twisting>> s(box);
  const int id = s.add_material(m);
  dem::Wall<double, 3> floor;
  floor.normal = V3::UnitZ(), floor.material = id;
  s.add_wall(floor);
  const double R = 0.005, mass = 2500 * 4.0 / 3 * std::numbers::pi * R * R * R;
  s.add_particle(V3(0, 0, R - mass * 9.81 / 1e4), V3::Zero(), R, id);
  s.particles.set_omega(0, V3(0, 0, omega0));
  s.gravity = V3(0, 0, -9.81);
  const double dt = s.step_limits().contact_time / 50;
  s.run(dt, std::lround(t / dt));
  return s;
}
}  // namespace

// Slipping: the twisting torque is held at μ_tw N = μ_tw m g, so the spin falls linearly,
// dω/dt = −μ_tw m g / I (I = 2/5 m R²); after 0.1 s within 0.1 % of ω0 − 0.1 μ_tw m g / I.
TEST(DemSlots, SDSTwistingSpinDownAtTheCap) {
  const double R = 0.005, mass = 2500 * 4.0 / 3 * std::numbers::pi * R * R * R;
  const double inertia = 0.4 * mass * R * R, mu = 1e-4, omega0 = 20;
  const auto s = spin_on_floor(omega0, 1.0, mu, 0.1);
  const double expected = omega0 - 0.1 * mu * mass * 9.81 / inertia;
  ASSERT_GT(expected, 0.0);
  EXPECT_NEAR(s.particles.omega(0)[2], expected, 1e-3 * expected);
  EXPECT_NEAR(s.particles.omega(0)[0], 0.0, 1e-12);
  std::printf("SDS twisting at the cap: omega(0.1 s) / analytic - 1 = %+.1e\n",
              s.particles.omega(0)[2] / expected - 1);
}

// Sticking: an undamped torsional spring k_tw on the sphere's inertia oscillates with
// ω(t) = ω0 cos(√(k_tw/I) t); half a period later the spin is −ω0 (within 1e-4).
TEST(DemSlots, SDSTwistingStickingOscillates) {
  const double R = 0.005, mass = 2500 * 4.0 / 3 * std::numbers::pi * R * R * R;
  const double inertia = 0.4 * mass * R * R, k_tw = 1e-6, omega0 = 0.01;
  const double half_period = std::numbers::pi * std::sqrt(inertia / k_tw);
  const auto s = spin_on_floor(omega0, k_tw, 1.0, half_period);
  EXPECT_NEAR(s.particles.omega(0)[2], -omega0, 1e-4 * omega0);
  std::printf("SDS twisting, sticking: omega(T/2) / (-omega0) - 1 = %+.1e\n",
              s.particles.omega(0)[2] / -omega0 - 1);
}

// Twisting has nothing to resist in 2D (spins are normal to the plane, n lies in it).
TEST(DemSlots, SDSTwistingIsZeroIn2D) {
  dem::ContactKinematics<double, 2> c;
  c.n = lbdem::Vec<double, 2>(0, 1), c.w_rel = dem::Ang<double, 2>(5.0), c.dt = 1e-3;
  c.delta = 1e-4, c.r_eff = 0.01, c.m_eff = 1, c.v_rel.setZero();
  double xi = 0;
  const dem::slot_pair_t<dem::SDSTwisting, double> p{1.0, 1.0, 1.0};
  EXPECT_EQ(dem::SDSTwisting::torque(p, dem::NormalContact<double>{1, 0, 0, 1}, c, xi)[0], 0.0);
}

// Mixing: LAMMPS pair granular's geometric means (exact for a like pair), the larger reference
// speed; and each slot's check names the bad value.
TEST(DemSlots, MixingRulesAndChecksOfTheLammpsSlots) {
  EXPECT_DOUBLE_EQ(dem::MassVelocityDamping::mix<double>({4}, {9}).gamma_n, 6);
  EXPECT_DOUBLE_EQ(dem::ViscoelasticDamping::mix<double>({4}, {9}).gamma_n, 6);
  const auto kn = dem::HertzKn::mix<double>({4e6, 1}, {9e6, 3});
  EXPECT_DOUBLE_EQ(kn.kn, 6e6);
  EXPECT_DOUBLE_EQ(kn.reference_speed, 3);
  const auto like = dem::ShearHistory::mix<double>({0.7, 0.3, 0.45}, {0.7, 0.3, 0.45});
  EXPECT_EQ(like.kt, 0.7);
  EXPECT_EQ(like.gamma_t, 0.3);
  EXPECT_EQ(like.friction, 0.45);
  const auto hooke = dem::Hooke::mix<double>({0.1}, {0.1});
  EXPECT_EQ(hooke.kn, 0.1);  // a like pair keeps k exactly
  const auto twist = dem::SDSTwisting::mix<double>({1, 4, 9}, {4, 9, 16});
  EXPECT_DOUBLE_EQ(twist.k, 2);
  EXPECT_DOUBLE_EQ(twist.gamma, 6);
  EXPECT_DOUBLE_EQ(twist.mu, 12);

  EXPECT_NE(error_of([] {
              dem::MassVelocityDamping::check<double>({-1}, 3);
            }).find("material 3: gamma_n = -1 must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              dem::HertzKn::check<double>({0, 1}, 0);
            }).find("stiffness = 0 must be finite and > 0 for the HertzKn normal law"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              dem::HertzKn::check<double>({1e6, -2}, 0);
            }).find("reference_speed = -2 must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              dem::SDSTwisting::check<double>({1, -1, 0}, 2);
            }).find("twisting parameters must be >= 0"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              dem::ShearHistory::check<double>({1, 0, 2e4}, 1);
            }).find("friction xmu = 20000 must be in [0, 1e4]"),
            std::string::npos);
  // an undefined material pair is refused by the table
  dem::PairTable<dem::PaperLaw, double> t;
  dem::Material<double> m;
  m.stiffness = 1;
  t.add(m);
  volatile int undefined = 4;  // not a constant: g++ would flag the refused index as out of bounds
  EXPECT_NE(error_of([&] { t.set_pair(0, undefined, m); }).find("material id = 4 is not defined"),
            std::string::npos);
}
