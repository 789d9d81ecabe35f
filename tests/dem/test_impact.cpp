// Normal and oblique impacts against analytic solutions.
// References: linear spring-dashpot (Schwager & Pöschel 2007; tests/data/
// linear_spring_dashpot_restitution.csv); Hertz theory (Johnson 1985); Chung Y.C., Ooi J.Y. (2011)
// Granular Matter 13:643-656, tests 1-8 (tests/data/chung_ooi_tests.csv).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "lbdem/dem.hpp"
#include "lbdem/scenes/two_body_impact.hpp"

namespace dem = lbdem::dem;
using V3 = lbdem::Vec<double, 3>;
using hooke_elastic =
    dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::NoTangential, dem::NoRolling>;
using hertz_tsuji =
    dem::ContactLaw<dem::Hertz, dem::TsujiDamping, dem::NoTangential, dem::NoRolling>;
using hertz_tsuji_na = dem::ContactLaw<dem::Hertz, dem::NoAttraction<dem::TsujiDamping>,
                                       dem::NoTangential, dem::NoRolling>;

namespace {
struct Row {
  double e, zeta, omega0_tc;
};
std::vector<Row> read_restitution_table() {
  std::ifstream in(std::string(LBDEM_TEST_DATA_DIR) + "/linear_spring_dashpot_restitution.csv");
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'e') continue;
    std::istringstream s(line);
    Row r{};
    char c;
    s >> r.e >> c >> r.zeta >> c >> r.omega0_tc;
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

// Hooke: restitution and contact time within 1 % of the analytic values for e = 0.1 .. 1.
TEST(DemImpact, HookeRestitutionAndContactTimeMatchTable) {
  const auto rows = read_restitution_table();
  ASSERT_EQ(rows.size(), 12u);
  for (const auto& row : rows) {
    dem::ImpactCase<double> c;
    c.body1.stiffness = c.body2.stiffness = 1e5;
    c.body1.density = c.body2.density = 2500;
    c.body1.restitution = c.body2.restitution = row.e;
    c.r1 = c.r2 = 0.005;
    c.v1 = V3(0, 0, -0.5), c.v2 = V3(0, 0, 0.5);
    const double m = 2500 * 4.0 / 3 * std::numbers::pi * std::pow(0.005, 3);
    const double meff = m / 2, w0 = std::sqrt(1e5 / meff);
    const double tc = row.omega0_tc / w0;
    c.dt = tc / 2000;
    const auto r = dem::run_impact<hooke_elastic>(c);
    const double e = (r.v1[2] - r.v2[2]) / 1.0;
    EXPECT_NEAR(e, row.e, 0.01 * row.e) << "e = " << row.e;
    EXPECT_NEAR(r.contact_time, tc, 0.01 * tc) << "e = " << row.e;
    // The same against a wall of the same stiffness (m_eff = m, mixed k = k).
    c.wall = true;
    c.v1 = V3(0, 0, -1);
    const auto rw = dem::run_impact<hooke_elastic>(c);
    const double tcw = row.omega0_tc / std::sqrt(1e5 / m);
    EXPECT_NEAR(rw.v1[2], row.e, 0.01 * row.e) << "wall, e = " << row.e;
    EXPECT_NEAR(rw.contact_time, tcw, 0.01 * tcw) << "wall, e = " << row.e;
  }
}

namespace {
// Chung & Ooi test 1/2 materials: (E, nu, rho, R, approach speed, wall?)
struct HertzCase {
  const char* name;
  double E, nu, rho, R, v;
  bool wall;
};
}  // namespace

// Hertz elastic impacts: peak force, maximum overlap and contact time within 2 % of theory.
TEST(DemImpact, ChungOoiTests1And2HertzElastic) {
  const HertzCase cases[] = {{"T1 glass", 4.8e10, 0.2, 2800, 0.01, 20.0, false},
                             {"T1 limestone", 2.0e10, 0.25, 2500, 0.01, 20.0, false},
                             {"T2 Al alloy", 7.0e10, 0.3, 2699, 0.1, 0.2, true},
                             {"T2 Mg alloy", 4.0e10, 0.35, 1800, 0.1, 0.2, true}};
  for (const auto& h : cases) {
    dem::ImpactCase<double> c;
    c.body1.youngs_modulus = h.E, c.body1.poisson_ratio = h.nu, c.body1.density = h.rho;
    c.body1.restitution = 1.0;
    c.body2 = c.body1;
    c.r1 = c.r2 = h.R;
    c.wall = h.wall;
    const double m = h.rho * 4.0 / 3 * std::numbers::pi * std::pow(h.R, 3);
    double meff, reff, estar;
    if (h.wall) {
      c.body2.youngs_modulus = std::numeric_limits<double>::infinity();
      c.v1 = V3(0, 0, -h.v);
      meff = m, reff = h.R, estar = h.E / (1 - h.nu * h.nu);
    } else {
      c.v1 = V3(0, 0, -h.v / 2), c.v2 = V3(0, 0, h.v / 2);
      meff = m / 2, reff = h.R / 2, estar = h.E / (2 * (1 - h.nu * h.nu));
    }
    const double dmax = dem::hertz_max_overlap(meff, reff, estar, h.v);
    const double fmax = 4.0 / 3 * estar * std::sqrt(reff) * std::pow(dmax, 1.5);
    const double tc = dem::hertz_contact_time(meff, reff, estar, h.v);
    c.dt = tc / 2000;
    const auto r = dem::run_impact<hertz_tsuji>(c);
    EXPECT_NEAR(r.max_overlap, dmax, 0.02 * dmax) << h.name;
    EXPECT_NEAR(r.peak_force, fmax, 0.02 * fmax) << h.name;
    EXPECT_NEAR(r.contact_time, tc, 0.02 * tc) << h.name;
    EXPECT_NEAR(r.v1[2], h.wall ? h.v : h.v / 2, 1e-3 * h.v) << h.name << " (elastic rebound)";
  }
}

// Chung & Ooi test 3: rebound restitution equals the prescribed e (Hertz + Tsuji, calibrated).
TEST(DemImpact, ChungOoiTest3RestitutionHertzTsuji) {
  for (const double E : {3.8e11, 1.0e11}) {  // aluminium oxide, cast iron
    for (double e : {0.1, 0.2, 0.4, 0.6, 0.8, 0.9, 1.0}) {
      dem::ImpactCase<double> c;
      c.body1.youngs_modulus = E, c.body1.poisson_ratio = E > 2e11 ? 0.23 : 0.25;
      c.body1.density = E > 2e11 ? 4000 : 7000;
      c.body1.restitution = e;
      c.body2 = c.body1;
      c.body2.youngs_modulus = std::numeric_limits<double>::infinity();
      c.r1 = 0.0025;
      c.wall = true;
      c.v1 = V3(0, 0, -3.9);
      const double m = c.body1.density * 4.0 / 3 * std::numbers::pi * std::pow(c.r1, 3);
      const double estar = E / (1 - c.body1.poisson_ratio * c.body1.poisson_ratio);
      c.dt = dem::hertz_contact_time(m, c.r1, estar, 3.9) / 2000;
      c.body2.restitution = e;  // same e on both sides: the geometric mean is e
      const auto r = dem::run_impact<hertz_tsuji>(c);
      EXPECT_NEAR(r.v1[2] / 3.9, e, 0.01 * e) << "E = " << E << ", e = " << e;
      const auto rn = dem::run_impact<hertz_tsuji_na>(c);
      EXPECT_NEAR(rn.v1[2] / 3.9, e, 0.01 * e) << "no attraction, E = " << E << ", e = " << e;
    }
  }
}

namespace {
// Sphere on a rigid wall or on a second sphere; returns the impact result.
dem::ImpactCase<double> hertz_case(double E, double nu, double rho, double R, double e, double mu,
                                   bool wall) {
  dem::ImpactCase<double> c;
  c.body1.youngs_modulus = E, c.body1.poisson_ratio = nu, c.body1.density = rho;
  c.body1.restitution = e, c.body1.friction = mu;
  c.body2 = c.body1;
  if (wall) c.body2.youngs_modulus = std::numeric_limits<double>::infinity();
  c.r1 = c.r2 = R;
  c.wall = wall;
  return c;
}
double contact_dt(const dem::ImpactCase<double>& c, double vn) {
  const double m = c.body1.density * 4.0 / 3 * std::numbers::pi * std::pow(c.r1, 3);
  const double estar = c.body1.youngs_modulus / (1 - c.body1.poisson_ratio * c.body1.poisson_ratio);
  return dem::hertz_contact_time(m / 2, c.r1 / 2, estar / 2, vn) / 1000;
}
// Gross sliding throughout the contact (Coulomb impulse J_t = mu J_n): for body 1,
//   Δv_t = −mu J_n / m,  Δω = mu J_n a / I,  J_n = m |Δv_n|  (measured normal impulse),
// so |Δv_t| / |Δv_n| = mu exactly and I Δω / (a m |Δv_t|) = 1.
void expect_gross_sliding(const dem::ImpactResult<double>& r, const V3& v0, const V3& w0, double R,
                          double mu, const char* what) {
  const double dvn = std::abs(r.v1[2] - v0[2]);
  const double dvt = std::abs(r.v1[0] - v0[0]);
  const double dw = std::abs(r.w1[1] - w0[1]);
  EXPECT_NEAR(dvt / dvn, mu, 0.01 * mu) << what;
  EXPECT_NEAR(r.i1 * dw / (R * r.m1 * dvt), 1.0, 0.01) << what;
}
}  // namespace

// Chung & Ooi test 4: oblique impact of an Al2O3 sphere (|v| = 3.9 m/s) on a rigid plane.
// Above tan θ = 3.5 mu (1+e) (32.6°) the sphere slides throughout: v_t' = v_t − mu (1+e) v_n and
// ω' R = 2.5 mu (1+e) v_n (rigid-body impulse theory); below it the contact sticks, |J_t| < mu J_n.
TEST(DemImpact, ChungOoiTest4ObliqueGrossSlidingAndSticking) {
  auto c = hertz_case(3.8e11, 0.23, 4000, 0.0025, 0.98, 0.092, true);
  for (double deg : {60.0, 70.0, 80.0}) {
    const double th = deg * std::numbers::pi / 180, vn = 3.9 * std::cos(th),
                 vt = 3.9 * std::sin(th);
    c.v1 = V3(vt, 0, -vn);
    c.dt = contact_dt(c, vn);
    const auto r = dem::run_impact<dem::HertzMindlin>(c);
    const double en = r.v1[2] / vn;
    EXPECT_NEAR(en, 0.98, 0.01) << deg;
    EXPECT_NEAR(r.v1[0], vt - 0.092 * (1 + en) * vn, 0.005 * vt) << deg;
    EXPECT_NEAR(r.w1[1] * c.r1, 2.5 * 0.092 * (1 + en) * vn, 0.01 * 2.5 * 0.092 * 2 * vn) << deg;
    expect_gross_sliding(r, c.v1, V3::Zero(), c.r1, 0.092, "test 4");
  }
  for (double deg : {2.0, 5.0, 10.0}) {
    const double th = deg * std::numbers::pi / 180, vn = 3.9 * std::cos(th),
                 vt = 3.9 * std::sin(th);
    c.v1 = V3(vt, 0, -vn);
    c.dt = contact_dt(c, vn);
    const auto r = dem::run_impact<dem::HertzMindlin>(c);
    EXPECT_LT(std::abs(r.v1[0] - vt), 0.9 * 0.092 * std::abs(r.v1[2] + vn)) << "sticks at " << deg;
  }
}

// Chung & Ooi test 5: steel sphere (R = 10 µm), v_n = 5 m/s, large v_t. In gross sliding
// (Ψ = v_t/(mu v_n) > 3.5(1+e) = 7) the normalised recoil is V'_t/(mu v_n) = Ψ − (1+e) and
// R ω'/(mu v_n) = 2.5 (1+e).
TEST(DemImpact, ChungOoiTest5NormalisedRecoilInGrossSliding) {
  auto c = hertz_case(2.08e11, 0.3, 7850, 1e-5, 1.0, 0.3, true);
  for (double vt : {15.0, 30.0, 70.0}) {
    c.v1 = V3(vt, 0, -5.0);
    c.dt = contact_dt(c, 5.0);
    const auto r = dem::run_impact<dem::HertzMindlin>(c);
    const double psi = vt / (0.3 * 5);
    EXPECT_NEAR(r.v1[0] / (0.3 * 5), psi - 2, 0.01 * psi) << vt;
    EXPECT_NEAR(r.w1[1] * c.r1 / (0.3 * 5), 5.0, 0.05) << vt;
  }
}

// Chung & Ooi tests 6-8: spinning spheres (Al alloy, R = 0.1 m, v_n = 0.2 m/s, e = 0.5,
// mu = 0.4). Test 6 on a plane, test 7 two identical spheres, test 8 a sphere on a sphere of
// 5 R and effectively infinite mass. With fast spin the contact slides throughout.
TEST(DemImpact, ChungOoiTests6To8SpinningSpheresSlide) {
  auto c = hertz_case(7.0e10, 0.33, 2700, 0.1, 0.5, 0.4, true);
  // test 6: ω R / v_n = 10 on the plane
  c.v1 = V3(0, 0, -0.2), c.w1 = V3(0, 20, 0);
  c.dt = contact_dt(c, 0.2);
  auto r = dem::run_impact<dem::HertzMindlin>(c);
  const double en6 = r.v1[2] / 0.2;
  EXPECT_NEAR(en6, 0.5, 0.01);
  EXPECT_NEAR(r.w1[1], 20 - 2.5 * 0.4 * (1 + en6) * 0.2 / 0.1, 0.01 * 20) << "test 6";
  expect_gross_sliding(r, c.v1, c.w1, c.r1, 0.4, "test 6");
  // test 7: two identical spheres, each spinning at 22 rad/s (relative slip 2 ω R)
  c = hertz_case(7.0e10, 0.33, 2700, 0.1, 0.5, 0.4, false);
  c.v1 = V3(0, 0, -0.2), c.v2 = V3(0, 0, 0.2), c.w1 = c.w2 = V3(0, 22, 0);
  c.dt = contact_dt(c, 0.4);
  r = dem::run_impact<dem::HertzMindlin>(c);
  const double en7 = (r.v1[2] - r.v2[2]) / 0.4;
  EXPECT_NEAR(en7, 0.5, 0.01);
  EXPECT_NEAR(r.w1[1], 22 - 2.5 * 0.4 * (1 + en7) * 0.2 / 0.1, 0.01 * 22) << "test 7";
  EXPECT_NEAR(r.w2[1], r.w1[1], 1e-9 * 22) << "test 7 symmetry";
  expect_gross_sliding(r, c.v1, c.w1, c.r1, 0.4, "test 7");
  // test 8: small sphere on a 5x larger sphere of (effectively) infinite mass
  c.r2 = 0.5;
  c.mass2 = 1e9;
  c.v1 = V3(0, 0, -0.2), c.v2 = V3::Zero(), c.w1 = V3(0, 20, 0), c.w2 = V3::Zero();
  r = dem::run_impact<dem::HertzMindlin>(c);
  const double en8 = r.v1[2] / 0.2;
  EXPECT_NEAR(en8, 0.5, 0.01);
  EXPECT_NEAR(r.w1[1], 20 - 2.5 * 0.4 * (1 + en8) * 0.2 / 0.1, 0.01 * 20) << "test 8";
  expect_gross_sliding(r, c.v1, c.w1, c.r1, 0.4, "test 8");
}

// Rolling (sticking) regime, analytic for Hooke with k_t = 2/7 k_n and e = 1: the tangential
// spring oscillates at the normal frequency, so during the contact it makes exactly half a
// period and the contact-point velocity reverses, v_c' = −v_c, while the contact sticks
// (ψ = v_t/(mu v_n) ≤ 3.5); above ψ = 3.5 it slides. Sphere on a plane (m_t = m/3.5) and two
// identical spheres (m_t = m/7, m* = m/2) both have ω_t = ω_n (Schäfer, Dippel & Wolf 1996).
TEST(DemImpact, HookeTangentialSpringStickingRegimeIsExact) {
  using law = dem::ContactLaw<dem::Hooke, dem::NoDamping, dem::LinearHistory, dem::NoRolling>;
  for (bool wall : {true, false}) {
    for (double psi : {0.5, 1.5, 2.5, 3.4, 4.0, 6.0}) {
      dem::ImpactCase<double> c;
      c.body1.stiffness = 1e7, c.body1.density = 2500, c.body1.restitution = 1.0;
      c.body1.friction = 0.3;
      c.body2 = c.body1;
      c.r1 = c.r2 = 0.005;
      c.wall = wall;
      const double vn = 1.0, vt = psi * 0.3 * vn;
      c.v1 = V3(vt, 0, -vn);
      const double m = 2500 * 4.0 / 3 * std::numbers::pi * std::pow(0.005, 3);
      c.dt = std::numbers::pi / std::sqrt(1e7 / (wall ? m : m / 2)) / 4000;
      if (!wall) c.v1 = V3(vt / 2, 0, -vn / 2), c.v2 = V3(-vt / 2, 0, vn / 2);
      const auto r = dem::run_impact<law>(c);
      // contact-point slip velocity of body 1 relative to body 2 (ω_y R lowers it)
      const double slip0 = vt;
      const double slip = (r.v1[0] - r.v2[0]) - c.r1 * (r.w1[1] + r.w2[1]);
      if (psi < 3.5) {
        EXPECT_NEAR(slip / slip0, -1.0, 0.01) << "psi = " << psi << (wall ? " wall" : " pair");
      } else {
        // sliding: the slip falls by 3.5 x (2 mu v_n) on a wall, 7 x mu v_n... per body pair
        const double drop = 2 * 3.5 * 0.3 * vn;
        EXPECT_NEAR(slip, slip0 - drop, 0.01 * slip0)
            << "psi = " << psi << (wall ? " wall" : " pair");
      }
    }
  }
}
