#include "lbdem/units/dem_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "warning_capture.hpp"

namespace {

using lbdem::InputError;
using lbdem::units::ContactTimes;
using lbdem::units::hertz_contact;
using lbdem::units::hooke_contact;
using lbdem::units::hooke_damping_for_restitution;
using std::numbers::pi;

struct Impact {
  double duration;
  double exit_speed;
};

// Independent check: integrate m x'' = -F(x, x') with RK4 from x = 0, x' = v0 until the overlap
// returns to zero, locating the crossing by linear interpolation.
template <class Force>
Impact integrate_impact(double m, double v0, double dt, Force force) {
  double x = 0.0, v = v0, t = 0.0;
  auto acc = [&](double xx, double vv) { return -force(xx, vv) / m; };
  for (;;) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * dt * k1v, k2v = acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const double k3x = v + 0.5 * dt * k2v, k3v = acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const double k4x = v + dt * k3v, k4v = acc(x + dt * k3x, v + dt * k3v);
    const double xn = x + dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (t > 0 && xn <= 0.0) {
      const double s = x / (x - xn);
      return {t + s * dt, -(v + s * (vn - v))};
    }
    x = xn;
    v = vn;
    t += dt;
  }
}

TEST(HookeContact, UndampedContactTimeIsHalfAPeriod) {
  const double k = 1e4, m = 1e-3;  // omega0 = sqrt(1e7) 1/s
  const ContactTimes c = hooke_contact(k, 0.0, m);
  EXPECT_NEAR(c.contact_time, pi * std::sqrt(m / k), 1e-15);
  EXPECT_DOUBLE_EQ(c.restitution, 1.0);
  EXPECT_NEAR(c.critical_step, 2.0 * std::sqrt(m / k), 1e-15);  // 2 / omega0 = 2 t_c / pi
  EXPECT_NEAR(c.recommended_step(), c.contact_time / 20.0, 1e-18);
  const Impact num =
      integrate_impact(m, 0.1, c.contact_time / 20000, [&](double x, double) { return k * x; });
  EXPECT_NEAR(num.duration / c.contact_time, 1.0, 1e-10);
  EXPECT_NEAR(num.exit_speed / 0.1, 1.0, 1e-10);
}

TEST(HookeContact, DampedContactTimeAndRestitutionMatchTheOde) {
  const double k = 2.5e3, m = 4e-4;
  for (double e : {0.9, 0.5, 0.1}) {
    const double gamma = hooke_damping_for_restitution(e, k, m);
    const ContactTimes c = hooke_contact(k, gamma, m);
    const double beta = gamma / (2 * m);
    EXPECT_NEAR(c.contact_time, pi / std::sqrt(k / m - beta * beta), 1e-15) << e;
    EXPECT_NEAR(c.restitution, e, 1e-12) << e;
    const Impact num = integrate_impact(m, 0.3, c.contact_time / 20000,
                                        [&](double x, double v) { return k * x + gamma * v; });
    EXPECT_NEAR(num.duration / c.contact_time, 1.0, 1e-10) << e;
    EXPECT_NEAR(num.exit_speed / 0.3, e, 1e-10) << e;
  }
}

TEST(HookeContact, OverdampedContactIsRefused) {
  const double k = 1e4, m = 1e-3;  // critical damping 2 sqrt(k m) = 6.3246 kg/s
  try {
    (void)hooke_contact(k, 7.0, m);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "lbdem: contact is overdamped: gamma_n / (2 m_eff) = 3500 1/s >= sqrt(k_n / "
                 "m_eff) = 3162.27766 1/s, so the particles never separate; lower gamma_n below 2 "
                 "sqrt(k_n m_eff) = 6.32455532 kg/s");
  }
  EXPECT_THROW((void)hooke_contact(k, 2.0 * std::sqrt(k * m), m), InputError);  // critical
  EXPECT_THROW((void)hooke_contact(-1.0, 0.0, m), InputError);
  EXPECT_THROW((void)hooke_damping_for_restitution(0.0, k, m), InputError);
  EXPECT_THROW((void)hooke_damping_for_restitution(1.2, k, m), InputError);
}

TEST(HertzContact, ContactTimeMatchesJohnsonAndTheOde) {
  // Glass beads of the paper: R = 1.5 mm, rho = 2500 kg/m^3, E = 70 GPa, nu = 0.22;
  // bead on bead: R* = R/2, m* = m/2, E* = E / (2 (1 - nu^2)).
  const double R = 1.5e-3, rho = 2500, E = 70e9, nu = 0.22;
  const double m = rho * 4.0 / 3.0 * pi * R * R * R;
  const double e_eff = E / (2 * (1 - nu * nu)), r_eff = R / 2, m_eff = m / 2;
  const double v = 0.2;
  const ContactTimes c = hertz_contact(e_eff, r_eff, m_eff, v);
  const double K = 4.0 / 3.0 * e_eff * std::sqrt(r_eff);
  const double delta_max = std::pow(5 * m_eff * v * v / (4 * K), 0.4);
  EXPECT_NEAR(c.contact_time, 2.9432751843 * delta_max / v, 1e-9 * c.contact_time);  // Johnson
  const Impact num = integrate_impact(m_eff, v, c.contact_time / 20000, [&](double x, double) {
    return x > 0 ? K * std::pow(x, 1.5) : 0.0;
  });
  EXPECT_NEAR(num.duration / c.contact_time, 1.0, 1e-10);
  EXPECT_NEAR(num.exit_speed / v, 1.0, 1e-10);
  // t_c ~ v^(-1/5): 32x faster impact, half the contact time.
  EXPECT_NEAR(hertz_contact(e_eff, r_eff, m_eff, 32 * v).contact_time / c.contact_time, 0.5, 1e-12);
  EXPECT_LT(c.critical_step, c.contact_time);
}

TEST(RayleighTime, GlassBead) {
  // pi R sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)) = 28.69 GPa.
  const double G = 70e9 / (2 * 1.22);
  EXPECT_NEAR(lbdem::units::rayleigh_time(1.5e-3, 2500, G, 0.22), 1.5245185850e-6, 1e-15);
  EXPECT_THROW((void)lbdem::units::rayleigh_time(1.5e-3, 2500, G, 0.5), InputError);
}

// The critical step is that of the explicit leapfrog / velocity-Verlet scheme as DEM codes run
// it, the damping force taken from the lagged half-step velocity:
//   v+ = v- + dt (-k x - c v-) / m,  x += dt v+.
// Just below the limit the amplitude stays bounded, just above it grows without bound.
double growth(double k, double c, double m, double dt) {
  double x = 1.0, v = 0.0, peak = 0.0;
  for (int n = 0; n < 20000; ++n) {
    v += dt * (-k * x - c * v) / m;
    x += dt * v;
    peak = std::max(peak, std::abs(x));
  }
  return peak;
}

TEST(CriticalStep, BoundsTheCentralDifferenceScheme) {
  const double k = 1e4, m = 1e-3;
  for (double e : {1.0, 0.5}) {
    const double gamma = e < 1.0 ? hooke_damping_for_restitution(e, k, m) : 0.0;
    const ContactTimes c = hooke_contact(k, gamma, m);
    EXPECT_LT(growth(k, gamma, m, 0.99 * c.critical_step), 10.0) << e;
    EXPECT_GT(growth(k, gamma, m, 1.01 * c.critical_step), 1e6) << e;
  }
}

TEST(CheckDemStep, RefusesUnstableAndWarnsForUnderResolvedSteps) {
  const ContactTimes c = hooke_contact(1e4, 0.0, 1e-3);  // t_c = 9.93e-4 s, limit 6.32e-4 s
  lbdem_units_test::WarningCapture w;
  lbdem::units::check_dem_step(c.recommended_step(), c);
  EXPECT_TRUE(w.seen.empty());
  lbdem::units::check_dem_step(c.contact_time / 10, c);
  ASSERT_EQ(w.seen.size(), 1U);
  EXPECT_NE(w.seen[0].find("with only 10 steps (< 20)"), std::string::npos) << w.seen[0];
  try {
    lbdem::units::check_dem_step(7e-4, c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "lbdem: DEM time step 0.0007 s is at or above the stable limit 0.000632455532 s "
                 "of the contact (t_c = 0.0009934588266 s); use at most t_c/20 = "
                 "4.967294133e-05 s");
  }
}

TEST(EffectiveMass, PairAndWall) {
  EXPECT_DOUBLE_EQ(lbdem::units::effective_mass(2.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(lbdem::units::effective_mass(2.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(lbdem::units::effective_mass(2.0, INFINITY), 2.0);
  EXPECT_THROW((void)lbdem::units::effective_mass(-1.0, 1.0), InputError);
}

}  // namespace
