// The LAMMPS laws (dem/lammps_laws.hpp) against reference values computed from LAMMPS's
// documented equations: tests/data/lammps_gran_reference.yaml (scripts/dem/
// lammps_gran_reference.py; LAMMPS doc/src/pair_gran.rst and the order of operations of
// src/GRANULAR/pair_gran_{hooke,hertz}_history.cpp, fix_wall_gran.cpp), in the style of LAMMPS's
// unittest/force-styles: forces and torques at the initial state, and state and forces after a
// few velocity-Verlet steps (the shear history advanced, projected and reset on slip). Then the
// laws' restitution and contact time against the linear spring-dashpot table (Schwager & Pöschel
// 2007; tests/data/linear_spring_dashpot_restitution.csv) and the Hertz solution (Johnson 1985).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "lbdem/dem.hpp"
#include "lbdem/scenes/two_body_impact.hpp"

namespace dem = lbdem::dem;
using V3 = lbdem::Vec<double, 3>;

namespace {
// ------------------------------------------------------------ the reference file
struct Case {
  std::map<std::string, std::string> field;  ///< "key: value" lines of the case
  std::vector<std::vector<double>> atoms;    ///< radius, mass, x, v, omega (11 numbers)
};

std::vector<double> numbers(const std::string& s) {
  std::vector<double> out;
  std::string t;
  for (char c : s)
    t += (c == '[' || c == ']' || c == ',' || c == '{' || c == '}' || c == ':') ? ' ' : c;
  std::istringstream in(t);
  std::string w;
  while (in >> w) {
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end && *end == '\0') out.push_back(v);
  }
  return out;
}

std::vector<Case> read_reference(double& epsilon) {
  std::ifstream in(std::string(LBDEM_TEST_DATA_DIR) + "/lammps_gran_reference.yaml");
  std::vector<Case> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("epsilon:", 0) == 0) epsilon = std::stod(line.substr(8));
    if (line.rfind("  - name: ", 0) == 0) {
      cases.emplace_back();
      cases.back().field["name"] = line.substr(10);
    } else if (line.rfind("      - {", 0) == 0) {
      cases.back().atoms.push_back(numbers(line));
    } else if (line.rfind("    ", 0) == 0 && line.find(": ") != std::string::npos &&
               !cases.empty()) {
      const auto p = line.find(": ");
      cases.back().field[line.substr(4, p - 4)] = line.substr(p + 2);
    }
  }
  return cases;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  std::string x;
  while (in >> x) w.push_back(x);
  return w;
}

/// pair_style gran/<kind>/history Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]
dem::lammps::GranCoefficients<double> coefficients(const std::string& style) {
  const auto w = words(style);
  dem::lammps::GranCoefficients<double> c;
  c.kn = std::stod(w[1]);
  if (w[2] != "NULL") c.kt = std::stod(w[2]);
  c.gamma_n = std::stod(w[3]);
  if (w[4] != "NULL") c.gamma_t = std::stod(w[4]);
  c.xmu = std::stod(w[5]);
  c.dampflag = std::stoi(w[6]);
  return c;
}

double worst_deviation = 0;  ///< largest |a − b| / scale seen by expect_close

/// |a − b| ≤ eps · scale for each component.
void expect_close(const std::vector<double>& got, const std::vector<double>& want, double scale,
                  double eps, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_NEAR(got[k], want[k], eps * scale) << what << " [" << k << "]";
    worst_deviation = std::max(worst_deviation, std::abs(got[k] - want[k]) / scale);
  }
}
double largest(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

template <class Law>
void run_case(const Case& c, double eps) {
  const std::string name = c.field.at("name");
  dem::Domain<double, 3> box;
  box.lo = V3::Constant(-5), box.hi = V3::Constant(5);
  dem::System<dem::Model<double, 3, Law>> s(box);
  s.settings.check_interval = 0, s.settings.warn_small_step = false;
  s.settings.start_overlap = 0.1;
  const int id = s.add_material(
      dem::lammps::gran_material<Law>(coefficients(c.field.at("pair_style")), 2500.0));
  for (const auto& a : c.atoms) {
    const auto i = s.add_particle(V3(a[2], a[3], a[4]), V3(a[5], a[6], a[7]), a[0], id, a[1]);
    s.particles.set_omega(i, V3(a[8], a[9], a[10]));
  }
  for (double f : numbers(c.field.at("frozen"))) {
    const V3 w = s.particles.omega(lbdem::index_t(f));
    s.particles.fix(lbdem::index_t(f));
    s.particles.set_omega(lbdem::index_t(f), w);  // LAMMPS fix freeze keeps the spin it had
  }
  if (c.field.at("wall") != "none") {
    dem::Wall<double, 3> floor;
    floor.normal = V3::UnitZ(), floor.material = id;
    s.add_wall(floor);
  }
  const auto n = std::size_t(s.particles.size());
  const auto gather = [&](auto get) {
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      const V3 v = get(lbdem::index_t(i));
      out.insert(out.end(), {v[0], v[1], v[2]});
    }
    return out;
  };
  const auto force = [&](lbdem::index_t i) { return s.particles.force(i); };
  const auto torque = [&](lbdem::index_t i) { return V3(s.particles.torque(i)); };
  const auto contacts = [&](const std::string& key) {
    const auto want = numbers(c.field.at(key));  // normal, tangential per contact
    std::vector<double> got;
    s.for_each_contact([&](const dem::ContactRecord<double, 3>& r) {
      got.push_back(r.f_normal.dot(r.normal));
      got.push_back(r.f_tangential.norm());
    });
    // a contact whose force vanished (limit_damping, F = 0) is not reported for a wall
    if (got.empty() && largest(want) == 0) return;
    expect_close(got, want, std::max(1.0, largest(want)), eps, name + " " + key);
  };

  s.initialize();
  const auto f0 = numbers(c.field.at("init_forces"));
  const double fscale = std::max(1.0, largest(f0));
  expect_close(gather(force), f0, fscale, eps, name + " init_forces");
  expect_close(gather(torque), numbers(c.field.at("init_torques")), fscale, eps,
               name + " init_torques");
  contacts("init_contacts");

  const double dt = std::stod(c.field.at("dt"));
  s.run(dt, std::stol(c.field.at("run_steps")));
  expect_close(gather([&](lbdem::index_t i) { return s.particles.position(i); }),
               numbers(c.field.at("run_x")), 1.0, eps, name + " run_x");
  const auto v1 = numbers(c.field.at("run_v"));
  expect_close(gather([&](lbdem::index_t i) { return s.particles.velocity(i); }), v1,
               std::max(1.0, largest(v1)), eps, name + " run_v");
  const auto w1 = numbers(c.field.at("run_omega"));
  expect_close(gather([&](lbdem::index_t i) { return V3(s.particles.omega(i)); }), w1,
               std::max(1.0, largest(w1)), eps, name + " run_omega");
  const auto f1 = numbers(c.field.at("run_forces"));
  expect_close(gather(force), f1, std::max(1.0, largest(f1)), eps, name + " run_forces");
  expect_close(gather(torque), numbers(c.field.at("run_torques")), std::max(1.0, largest(f1)), eps,
               name + " run_torques");
  contacts("run_contacts");
}
}  // namespace

TEST(DemLammpsLaws, GranHistoryMatchesReferenceForces) {
  double eps = 0;
  const auto cases = read_reference(eps);
  ASSERT_EQ(cases.size(), 11u);
  ASSERT_GT(eps, 0.0);
  int slips = 0, tensile = 0, walls = 0, hertz = 0;
  for (const auto& c : cases) {
    const auto style = c.field.at("pair_style");
    const bool limited = style.find("limit_damping") != std::string::npos;
    if (style.rfind("gran/hooke/history", 0) == 0) {
      if (limited)
        run_case<dem::LammpsGranHookeHistoryLimitDamping>(c, eps);
      else
        run_case<dem::LammpsGranHookeHistory>(c, eps);
    } else {
      ASSERT_EQ(style.rfind("gran/hertz/history", 0), 0u) << style;
      ++hertz;
      if (limited)
        run_case<dem::LammpsGranHertzHistoryLimitDamping>(c, eps);
      else
        run_case<dem::LammpsGranHertzHistory>(c, eps);
    }
    slips += c.field.at("run_contacts").find("slip: true") != std::string::npos;
    tensile += c.field.at("init_contacts").find("normal_force: -") != std::string::npos;
    walls += c.field.at("wall") != "none";
  }
  std::printf("LAMMPS gran reference: %zu cases, largest deviation %.1e of the force scale\n",
              cases.size(), worst_deviation);
  // the table covers the branches that differ from lbdem's own laws
  EXPECT_GE(slips, 3);
  EXPECT_GE(tensile, 1);
  EXPECT_EQ(walls, 2);
  EXPECT_EQ(hertz, 4);
}

// pair_style's NULLs and dampflag, and LAMMPS's refusals, as gran_material resolves them.
TEST(DemLammpsLaws, GranCoefficientsFollowPairStyle) {
  using Law = dem::LammpsGranHookeHistory;
  dem::lammps::GranCoefficients<double> c;
  c.kn = 2e5, c.gamma_n = 50, c.xmu = 0.5;
  auto m = dem::lammps::gran_material<Law>(c, 1.0);
  EXPECT_DOUBLE_EQ(m.tangential.stiffness, 2e5 * 2 / 7);  // Kt NULL: 2/7 Kn
  EXPECT_DOUBLE_EQ(m.tangential.damping, 25.0);           // gamma_t NULL: gamma_n / 2
  c.kt = 7e4, c.gamma_t = 30, c.dampflag = 0;
  m = dem::lammps::gran_material<Law>(c, 1.0);
  EXPECT_DOUBLE_EQ(m.tangential.stiffness, 7e4);
  EXPECT_DOUBLE_EQ(m.tangential.damping, 0.0);  // dampflag 0
  const auto error_of = [](dem::lammps::GranCoefficients<double> bad) {
    try {
      dem::lammps::gran_material<Law>(bad, 1.0);
    } catch (const lbdem::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  auto bad = c;
  bad.xmu = 2e4;
  EXPECT_NE(error_of(bad).find("xmu = 20000 must be in [0, 1e4]"), std::string::npos);
  bad = c, bad.dampflag = 2;
  EXPECT_NE(error_of(bad).find("dampflag = 2 must be 0 or 1"), std::string::npos);
  bad = c, bad.kn = -1;
  EXPECT_NE(error_of(bad).find("Kn = -1"), std::string::npos);
  // a zero Kt is refused by the slot (its slip reset divides by k_t)
  dem::System<dem::Model<double, 3, Law>> s(dem::Domain<double, 3>{});
  auto zero_kt = dem::lammps::gran_material<Law>(c, 1.0);
  zero_kt.tangential.stiffness = 0;
  try {
    s.add_material(zero_kt);
    FAIL() << "accepted k_t = 0";
  } catch (const lbdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tangential stiffness k_t = 0"), std::string::npos);
  }
}

namespace {
struct Row {
  double e, zeta, omega0_tc;
};
std::vector<Row> restitution_table() {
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

// gran/hooke/history's dashpot m* γ_n: a head-on impact is the linear oscillator
// m* x'' + m* γ_n x' + k x = 0, so γ_n = 2 ζ ω0 gives the table's e and ω0 t_c (Δt = t_c/2000:
// errors ~5e-4; the contact time counts whole steps).
TEST(DemLammpsLaws, GranHookeRestitutionAndContactTimeMatchTable) {
  using Law = dem::LammpsGranHookeHistory;
  const auto rows = restitution_table();
  ASSERT_EQ(rows.size(), 12u);
  double worst_e = 0, worst_tc = 0;
  const double k = 1e5, rho = 2500, r = 0.005;
  const double m = rho * 4.0 / 3 * std::numbers::pi * r * r * r;
  for (const auto& row : rows) {
    for (const bool wall : {false, true}) {
      const double meff = wall ? m : m / 2, w0 = std::sqrt(k / meff);
      dem::lammps::GranCoefficients<double> c;
      c.kn = k, c.gamma_n = 2 * row.zeta * w0, c.xmu = 0.5;
      const auto mat = dem::lammps::gran_material<Law>(c, rho);
      dem::ImpactCase<double> ic;
      ic.r1 = ic.r2 = r, ic.wall = wall;
      ic.v1 = wall ? V3(0, 0, -1) : V3(0, 0, -0.5);
      ic.v2 = wall ? V3::Zero() : V3(0, 0, 0.5);
      const double tc = row.omega0_tc / w0;
      ic.dt = tc / 2000;
      const auto res = dem::run_impact<Law>(ic, mat, mat);
      const double e = res.v1[2] - res.v2[2];
      EXPECT_NEAR(e, row.e, 2e-3 * row.e) << "e = " << row.e << (wall ? " (wall)" : "");
      EXPECT_NEAR(res.contact_time, tc, 2e-3 * tc) << "e = " << row.e << (wall ? " (wall)" : "");
      worst_e = std::max(worst_e, std::abs(e / row.e - 1));
      worst_tc = std::max(worst_tc, std::abs(res.contact_time / tc - 1));
    }
  }
  std::printf("gran/hooke/history impacts: |e/e_table - 1| <= %.1e, |t_c/t_table - 1| <= %.1e\n",
              worst_e, worst_tc);
}

// The law's step limits are those of the same oscillator: t_c = π / √(k/m* − γ_n²/4).
TEST(DemLammpsLaws, GranHookeStepLimits) {
  using Law = dem::LammpsGranHookeHistory;
  dem::Domain<double, 3> box;
  box.lo = V3::Zero(), box.hi = V3::Constant(1);
  dem::System<dem::Model<double, 3, Law>> s(box);
  dem::lammps::GranCoefficients<double> c;
  c.kn = 1e4, c.gamma_n = 40, c.xmu = 0.3;
  const int id = s.add_material(dem::lammps::gran_material<Law>(c, 2500.0));
  s.add_particle(V3(0.3, 0.5, 0.5), V3::Zero(), 0.01, id);
  s.add_particle(V3(0.6, 0.5, 0.5), V3::Zero(), 0.01, id);
  const double meff = 2500 * 4.0 / 3 * std::numbers::pi * 1e-6 / 2;
  const auto lim = s.step_limits();
  EXPECT_NEAR(lim.contact_time, std::numbers::pi / std::sqrt(1e4 / meff - 400), 1e-12);
  const double w0 = std::sqrt(1e4 / meff), zeta = 40 / (2 * w0);
  EXPECT_NEAR(lim.stable_step, 2 * (std::sqrt(1 + zeta * zeta) - zeta) / w0, 1e-12);
}

// gran/hertz/history without damping is the Hertz solution with k_n = 4/3 E*: peak overlap,
// peak force and contact time of an elastic impact within 0.1 % (Johnson 1985, as in
// DemImpact.ChungOoiTests1And2HertzElastic), head-on and against a wall.
TEST(DemLammpsLaws, GranHertzElasticImpactMatchesHertzTheory) {
  using Law = dem::LammpsGranHertzHistory;
  const double kn = 6.4e10, rho = 2800, r = 0.01, v = 2.0;
  const double m = rho * 4.0 / 3 * std::numbers::pi * r * r * r;
  dem::lammps::GranCoefficients<double> c;
  c.kn = kn, c.gamma_n = 0, c.xmu = 0.5;
  const auto mat = dem::lammps::gran_material<Law>(c, rho);
  for (const bool wall : {false, true}) {
    const double meff = wall ? m : m / 2, reff = wall ? r : r / 2, estar = 0.75 * kn;
    dem::ImpactCase<double> ic;
    ic.r1 = ic.r2 = r, ic.wall = wall;
    ic.v1 = wall ? V3(0, 0, -v) : V3(0, 0, -v / 2);
    ic.v2 = wall ? V3::Zero() : V3(0, 0, v / 2);
    const double dmax = dem::hertz_max_overlap(meff, reff, estar, v);
    const double tc = dem::hertz_contact_time(meff, reff, estar, v);
    ic.dt = tc / 4000;
    const auto res = dem::run_impact<Law>(ic, mat, mat);
    EXPECT_NEAR(res.max_overlap, dmax, 1e-3 * dmax) << (wall ? "wall" : "pair");
    EXPECT_NEAR(res.peak_force, kn * std::sqrt(reff * dmax) * dmax,
                1e-3 * kn * std::sqrt(reff) * std::pow(dmax, 1.5))
        << (wall ? "wall" : "pair");
    EXPECT_NEAR(res.contact_time, tc, 1e-3 * tc) << (wall ? "wall" : "pair");
    EXPECT_NEAR(res.v1[2] - res.v2[2], v, 1e-6 * v) << (wall ? "wall" : "pair") << ": elastic";
    std::printf("gran/hertz/history elastic %s: delta_max %+.1e, F_max %+.1e, t_c %+.1e\n",
                wall ? "wall" : "pair", res.max_overlap / dmax - 1,
                res.peak_force / (kn * std::sqrt(reff * dmax) * dmax) - 1,
                res.contact_time / tc - 1);
  }
}

// Where the LAMMPS law and lbdem's default differ, on one separating contact whose dashpot pulls
// (F_n < 0): LAMMPS caps F_t at xmu |F_n| and keeps friction, LinearHistory at μ max(F_n, 0) = 0.
TEST(DemLammpsLaws, TensileContactKeepsFrictionOnlyInTheLammpsLaw) {
  const auto tangential = [](auto law_tag, auto material) {
    using Law = decltype(law_tag);
    dem::Domain<double, 3> box;
    box.lo = V3::Constant(-1), box.hi = V3::Constant(1);
    dem::System<dem::Model<double, 3, Law>> s(box);
    s.settings.start_overlap = 0.1, s.settings.warn_small_step = false;
    const int id = s.add_material(material);
    s.add_particle(V3(0, 0, 0), V3(0.4, 0, 2.0), 0.5, id, 1.309);
    s.add_particle(V3(0.02, 0.01, -0.9995), V3(0, 0, -2.0), 0.5, id, 1.309);
    s.initialize();
    double fn = 0, ft = 0;
    s.for_each_contact([&](const dem::ContactRecord<double, 3>& r) {
      fn = r.f_normal.dot(r.normal), ft = r.f_tangential.norm();
    });
    EXPECT_LT(fn, 0.0);
    return ft;
  };
  dem::lammps::GranCoefficients<double> c;
  c.kn = 2e5, c.gamma_n = 50, c.xmu = 0.5;
  EXPECT_GT(tangential(dem::LammpsGranHookeHistory{},
                       dem::lammps::gran_material<dem::LammpsGranHookeHistory>(c, 2500.0)),
            1.0);
  using Ours =
      dem::ContactLaw<dem::Hooke, dem::MassVelocityDamping, dem::LinearHistory, dem::NoRolling>;
  dem::MaterialOf<Ours, double> ours;
  ours.normal.stiffness = 2e5, ours.damping.gamma_n = 50, ours.tangential.friction = 0.5;
  ours.tangential.damping_ratio = 0.5;
  EXPECT_EQ(tangential(Ours{}, ours), 0.0);
}
