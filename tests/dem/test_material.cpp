// Materials, mixing rules and damping calibration.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lbdem/dem.hpp"

namespace dem = lbdem::dem;

TEST(DemMaterial, DampingRatioMatchesReferenceTable) {
  // linear_spring_dashpot_restitution.csv: zeta = -ln e / sqrt(pi^2 + ln^2 e)
  EXPECT_NEAR(dem::damping_ratio_from_restitution(0.5), 0.215454, 1e-6);
  EXPECT_NEAR(dem::damping_ratio_from_restitution(0.1), 0.591155, 1e-6);
  EXPECT_NEAR(dem::damping_ratio_from_restitution(1.0), 0.0, 1e-15);
}

TEST(DemMaterial, TsujiCalibrationInvertsRestitution) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const double a = dem::tsuji_alpha_from_restitution(e);
    EXPECT_NEAR(dem::tsuji_restitution(a), e, 1e-6) << "e = " << e;
    const double an = dem::tsuji_alpha_from_restitution(e, dem::Attraction::clamped);
    EXPECT_NEAR(dem::tsuji_restitution(an, dem::Attraction::clamped), e, 1e-6)
        << "no attraction, e = " << e;
    // without the clamp the dashpot also pulls the parting bodies back, so the clamped contact
    // needs a stronger dashpot for the same e
    EXPECT_GT(an, a - 1e-12);
  }
  EXPECT_NEAR(dem::tsuji_restitution(0.0), 1.0, 1e-6);
}

TEST(DemMaterial, MixingRules) {
  using law =
      dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory, dem::NoRolling>;
  dem::PairTable<law, double> t;
  dem::Material<double> a, b;
  a.stiffness = 100, b.stiffness = 300;
  a.youngs_modulus = 1e9, a.poisson_ratio = 0.25;
  b.youngs_modulus = 3e9, b.poisson_ratio = 0.3;
  a.restitution = 0.4, b.restitution = 0.9;
  a.friction = 0.2, b.friction = 0.8;
  t.add(a), t.add(b);
  const auto& ab = t.pair(0, 1);
  const auto& ba = t.pair(1, 0);
  EXPECT_DOUBLE_EQ(ab.normal.kn, 2 * 100.0 * 300 / 400);
  EXPECT_DOUBLE_EQ(ab.normal.kn, ba.normal.kn);
  EXPECT_EQ(t.pair(0, 0).normal.kn, 100.0);
  EXPECT_NEAR(ab.damping.restitution, 0.6, 1e-12);
  EXPECT_NEAR(ab.tangential.friction, 0.4, 1e-12);
  // Hertz and Mindlin moduli
  using hertz = dem::ContactLaw<dem::Hertz, dem::TsujiDamping, dem::Mindlin, dem::NoRolling>;
  dem::PairTable<hertz, double> h;
  h.add(a), h.add(b);
  EXPECT_NEAR(h.pair(0, 1).normal.e_star, 1.0 / ((1 - 0.0625) / 1e9 + (1 - 0.09) / 3e9), 1e-3);
  EXPECT_NEAR(h.pair(0, 1).tangential.g_star,
              1.0 / (2 * (2 - 0.25) * (1 + 0.25) / 1e9 + 2 * (2 - 0.3) * (1 + 0.3) / 3e9), 1e-3);
  // a rigid wall (E = inf) leaves only the particle's compliance
  dem::Material<double> rigid;
  rigid.youngs_modulus = std::numeric_limits<double>::infinity();
  h.add(rigid);
  EXPECT_NEAR(h.pair(0, 2).normal.e_star, 1e9 / (1 - 0.0625), 1e-3);
}

TEST(DemMaterial, BadInputIsRefusedWithRange) {
  dem::PairTable<dem::PaperLaw, double> t;
  auto expect_msg = [&](dem::Material<double> m, const char* what) {
    try {
      t.add(m);
      FAIL() << "accepted " << what;
    } catch (const lbdem::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  dem::Material<double> m;
  m.stiffness = 1;
  m.restitution = 0;
  expect_msg(m, "restitution = 0 must be in (0, 1]");
  m.restitution = 1.2;
  expect_msg(m, "restitution = 1.2 must be in (0, 1]");
  m = {};
  m.damping_ratio = 1.5;
  expect_msg(m, "overdamped");
  m = {};
  m.density = -1;
  expect_msg(m, "density = -1");
  m = {};
  m.friction = -0.1;
  expect_msg(m, "friction = -0.1");
  m = {};
  m.poisson_ratio = 0.7;
  expect_msg(m, "poisson_ratio = 0.7 must be in (-1, 0.5]");
}
