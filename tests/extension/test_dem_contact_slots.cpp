// Contact-law slots defined outside include/ (radius_scaled_spring.hpp, a normal law;
// constant_rolling_torque.hpp, a rolling model), each one file, composed with lbdem's slots and
// run in small DEM scenes against analytic solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "constant_rolling_torque.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/scenes/two_body_impact.hpp"
#include "radius_scaled_spring.hpp"

namespace dem = lbdem::dem;
using V3 = lbdem::Vec<double, 3>;

// Undamped, frictionless head-on impacts with k_n = 2 κ R*: the contact lasts π/ω,
// ω = √(2 κ R*/m*) (the linear oscillator m* x'' + k x = 0), and the rebound is elastic; the
// stiffness follows the pair's size, so unequal pairs and the wall (R* = R) last differently.
// Δt = t_c/2000, the contact time counted in whole steps: within 1.5e-3.
TEST(DemExtension, RadiusScaledSpringContactTimeIsPiOverOmega) {
  using Law = dem::ContactLaw<extension::RadiusScaledSpring, dem::NoDamping, dem::NoTangential,
                              dem::NoRolling>;
  dem::MaterialOf<Law, double> m;
  m.density = 2500, m.normal.modulus = 2e7;
  struct Pair {
    double r1, r2;
    bool wall;
  };
  double previous = 0;
  for (const Pair& p :
       {Pair{0.005, 0.005, false}, Pair{0.005, 0.002, false}, Pair{0.005, 0.005, true}}) {
    const double m1 = 2500 * 4.0 / 3 * std::numbers::pi * std::pow(p.r1, 3);
    const double m2 = 2500 * 4.0 / 3 * std::numbers::pi * std::pow(p.r2, 3);
    const double meff = p.wall ? m1 : m1 * m2 / (m1 + m2);
    const double reff = p.wall ? p.r1 : p.r1 * p.r2 / (p.r1 + p.r2);
    const double tc = std::numbers::pi / std::sqrt(2 * 2e7 * reff / meff);
    dem::ImpactCase<double> c;
    c.r1 = p.r1, c.r2 = p.r2, c.wall = p.wall;
    c.v1 = V3(0, 0, -0.3);
    c.dt = tc / 2000;
    const auto r = dem::run_impact<Law>(c, m, m);
    EXPECT_NEAR(r.contact_time, tc, 1.5e-3 * tc) << p.r1 << " " << p.r2 << (p.wall ? " wall" : "");
    const double u = r.v1[2] - r.v2[2];  // relative normal speed after: elastic
    EXPECT_NEAR(u, 0.3, 1e-6) << p.r1 << " " << p.r2 << (p.wall ? " wall" : "");
    EXPECT_NE(r.contact_time, previous);
    std::printf("radius-scaled spring R1 = %g, R2 = %g%s: t_c / (pi/omega) - 1 = %+.1e\n", p.r1,
                p.r2, p.wall ? " (wall)" : "", r.contact_time / tc - 1);
    previous = r.contact_time;
  }
  // and the system's step limits come from the slot
  dem::Domain<double, 3> box;
  box.lo = V3::Zero(), box.hi = V3::Constant(1);
  dem::System<dem::Model<double, 3, Law>> s(box);
  const int id = s.add_material(m);
  s.add_particle(V3(0.3, 0.5, 0.5), V3::Zero(), 0.005, id);
  s.add_particle(V3(0.6, 0.5, 0.5), V3::Zero(), 0.005, id);
  const double meff = 2500 * 4.0 / 3 * std::numbers::pi * std::pow(0.005, 3) / 2;
  EXPECT_NEAR(s.step_limits().contact_time, std::numbers::pi / std::sqrt(2 * 2e7 * 0.0025 / meff),
              1e-15);
  // a bad parameter is refused by the slot's own check
  m.normal.modulus = -1;
  try {
    s.add_material(m);
    FAIL() << "accepted a negative modulus";
  } catch (const lbdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("modulus = -1 must be finite and > 0"), std::string::npos);
  }
}

// A sphere rolling without slip on a floor under a constant rolling torque μ_r R N: from
// m dv/dt = f, I dω/dt = −f R − μ_r R N and v = ω R, dv/dt = −(5/7) μ_r g (I = 2/5 m R²).
// The measured deceleration over 0.05–0.35 s is within 0.1 % of it, and the sphere keeps rolling
// (v = ω R to 0.1 %).
TEST(DemExtension, ConstantRollingTorqueDeceleratesAtFiveSeventhsMuG) {
  using Law = dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory,
                              extension::ConstantRollingTorque>;
  dem::MaterialOf<Law, double> m;
  m.density = 2500, m.normal.stiffness = 1e4, m.damping.restitution = 0.3;
  m.tangential.friction = 1.0, m.tangential.damping_ratio = 1.0;
  m.rolling.friction = 0.02;
  dem::Domain<double, 3> box;
  box.lo = V3(-1, -1, 0), box.hi = V3(1, 1, 1);
  dem::System<dem::Model<double, 3, Law>> s(box);
  const int id = s.add_material(m);
  dem::Wall<double, 3> floor;
  floor.normal = V3::UnitZ(), floor.material = id;
  s.add_wall(floor);
  const double R = 0.005, g = 9.81, v0 = 0.1;
  const double mass = 2500 * 4.0 / 3 * std::numbers::pi * R * R * R;
  const double settle = mass * g / 1e4;  // static overlap
  s.add_particle(V3(0, 0, R - settle), V3(v0, 0, 0), R, id);
  s.particles.set_omega(0, V3(0, v0 / (R - settle), 0));
  s.gravity = V3(0, 0, -g);
  const double dt = s.step_limits().contact_time / 50;
  const auto speed_at = [&](double t) {
    s.run(dt, std::lround((t - s.time()) / dt));
    return s.particles.velocity(0)[0];
  };
  const double t1 = 0.05, t2 = 0.35;
  const double u1 = speed_at(t1), u2 = speed_at(t2);
  const double a = (u1 - u2) / (t2 - t1), expected = 5.0 / 7 * 0.02 * g;
  EXPECT_NEAR(a, expected, 1e-3 * expected);
  std::printf("constant rolling torque: deceleration / (5/7 mu_r g) - 1 = %+.1e\n",
              a / expected - 1);
  EXPECT_NEAR(s.particles.omega(0)[1] * R, u2, 1e-3 * u2);
}
