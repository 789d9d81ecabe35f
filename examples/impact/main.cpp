// Chung & Ooi (2011) DEM impact benchmarks, tests 1-8 (Granular Matter 13:643-656), with the
// material data of tests/data/chung_ooi_tests.csv. Writes one CSV per test (the columns the
// paper plots, with the analytic limits beside them) and summary.json; plot them with
// scripts/dem/plot_chung_ooi.py.
//
//   impact --test 4 --out out/impact          # one test
//   impact --test 0 --out out/impact          # all eight
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>

#include "lbdem/dem.hpp"
#include "lbdem/io/cli.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/scenes/two_body_impact.hpp"

namespace dem = lbdem::dem;
namespace io = lbdem::io;
using V3 = lbdem::Vec<double, 3>;
using lbdem::require;

namespace {
constexpr double pi = std::numbers::pi;

struct Options {
  int test = 0;
  std::string law = "hertz";
  std::string out = "impact_out";
  int points = 24;
  double steps_per_contact = 1000;
};

dem::Material<double> material(double E, double nu, double rho, double e, double mu) {
  dem::Material<double> m;
  m.youngs_modulus = E, m.poisson_ratio = nu, m.density = rho, m.restitution = e, m.friction = mu;
  // Hooke variant: the linear stiffness that gives the Hertz peak overlap is set per case below
  return m;
}
double sphere_mass(double rho, double r) { return rho * 4.0 / 3 * pi * r * r * r; }

// Chooses Δt from the Hertz contact time of the case, then runs it with the selected law.
dem::ImpactResult<double> run(dem::ImpactCase<double> c, const Options& o, double vn_rel) {
  const double m1 = sphere_mass(c.body1.density, c.r1);
  const double m2 = c.wall ? INFINITY : (c.mass2 ? *c.mass2 : sphere_mass(c.body2.density, c.r2));
  const double meff = c.wall ? m1 : m1 * m2 / (m1 + m2);
  const double reff = c.wall ? c.r1 : c.r1 * c.r2 / (c.r1 + c.r2);
  const double estar = dem::Hertz::mix(dem::Hertz::from(c.body1), dem::Hertz::from(c.body2)).e_star;
  const double tc = dem::hertz_contact_time(meff, reff, estar, std::max(vn_rel, 1e-3));
  c.dt = tc / o.steps_per_contact;
  if (o.law == "hooke") {
    // linear spring with the Hertz maximum overlap at this speed: k = m* v² / δ_max²
    const double dmax = dem::hertz_max_overlap(meff, reff, estar, std::max(vn_rel, 1e-3));
    c.body1.stiffness = c.body2.stiffness = 2 * meff * vn_rel * vn_rel / (dmax * dmax);
    if (c.wall) c.body2.stiffness = std::numeric_limits<double>::infinity(), c.body1.stiffness /= 2;
    c.dt = pi * std::sqrt(meff / (c.body1.stiffness * (c.wall ? 2 : 1))) / o.steps_per_contact;
    return dem::run_impact<
        dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory, dem::NoRolling>>(
        c);
  }
  return dem::run_impact<dem::HertzMindlin>(c);
}

io::Json normal_elastic(int test, const Options& o) {
  // test 1: glass spheres, 10 m/s each; test 2: Al alloy sphere on a rigid plane, 0.2 m/s
  dem::ImpactCase<double> c;
  const bool wall = test == 2;
  c.body1 = wall ? material(7.0e10, 0.3, 2699, 1.0, 0.0) : material(4.8e10, 0.2, 2800, 1.0, 0.35);
  c.body2 = c.body1;
  if (wall) c.body2.youngs_modulus = INFINITY;
  c.r1 = c.r2 = wall ? 0.1 : 0.01;
  c.wall = wall;
  const double v = wall ? 0.2 : 20.0;
  c.v1 = wall ? V3(0, 0, -v) : V3(0, 0, -v / 2);
  c.v2 = wall ? V3::Zero() : V3(0, 0, v / 2);
  c.record = true;
  const auto r = run(c, o, v);
  const double m = sphere_mass(c.body1.density, c.r1);
  const double meff = wall ? m : m / 2, reff = wall ? c.r1 : c.r1 / 2;
  const double estar = wall ? 7.0e10 / (1 - 0.09) : 4.8e10 / (2 * (1 - 0.04));
  io::CsvWriter w(o.out + "/impact_test" + std::to_string(test) + ".csv",
                  {"t", "overlap", "force", "force_hertz_of_overlap"});
  for (std::size_t k = 0; k < r.t.size(); ++k)
    w.row({r.t[k], r.overlap[k], r.force[k],
           4.0 / 3 * estar * std::sqrt(reff) * std::pow(r.overlap[k], 1.5)});
  const double dmax = dem::hertz_max_overlap(meff, reff, estar, v);
  io::Json j = io::Json::object();
  j["peak_force"] = r.peak_force;
  j["peak_force_theory"] = 4.0 / 3 * estar * std::sqrt(reff) * std::pow(dmax, 1.5);
  j["max_overlap"] = r.max_overlap;
  j["max_overlap_theory"] = dmax;
  j["contact_time"] = r.contact_time;
  j["contact_time_theory"] = dem::hertz_contact_time(meff, reff, estar, v);
  return j;
}

io::Json restitution_sweep(const Options& o) {
  io::CsvWriter w(o.out + "/impact_test3.csv", {"e_prescribed", "e_alumina", "e_cast_iron"});
  double worst = 0;
  for (int k = 0; k < o.points; ++k) {
    const double e = 0.05 + 0.95 * k / (o.points - 1);
    double meas[2];
    for (int mat = 0; mat < 2; ++mat) {
      dem::ImpactCase<double> c;
      c.body1 = mat == 0 ? material(3.8e11, 0.23, 4000, e, 0) : material(1.0e11, 0.25, 7000, e, 0);
      c.body2 = c.body1, c.body2.youngs_modulus = INFINITY;
      c.r1 = 0.0025, c.wall = true, c.v1 = V3(0, 0, -3.9);
      meas[mat] = run(c, o, 3.9).v1[2] / 3.9;
      worst = std::max(worst, std::abs(meas[mat] - e) / e);
    }
    w.row({e, meas[0], meas[1]});
  }
  io::Json j = io::Json::object();
  j["max_relative_error_e"] = worst;
  return j;
}

// Tests 4-8: oblique / spinning impacts. Body 1's tangential axis is x, its spin axis y.
io::Json oblique(int test, const Options& o) {
  const char* name = "";
  io::Json j = io::Json::object();
  std::string file = o.out + "/impact_test" + std::to_string(test) + ".csv";
  io::CsvWriter w(file, {"x", "vt_out", "vn_out", "omega_out", "y1", "y2", "y1_sliding_limit",
                         "y2_sliding_limit"});
  for (int k = 0; k < o.points; ++k) {
    dem::ImpactCase<double> c;
    double x = 0, y1 = 0, y2 = 0, y1s = 0, y2s = 0, vn = 0;
    if (test == 4) {  // Al2O3 on a plane, |v| = 3.9 m/s, incidence 1..89 deg from the normal
      name =
          "x = incident angle (deg); y1 = tangential restitution e_t = v_t'/v_t; y2 = omega' "
          "(rad/s)";
      c.body1 = material(3.8e11, 0.23, 4000, 0.98, 0.092);
      c.body2 = c.body1, c.body2.youngs_modulus = INFINITY;
      c.r1 = 0.0025, c.wall = true;
      x = 1 + 88.0 * k / (o.points - 1);
      vn = 3.9 * std::cos(x * pi / 180);
      c.v1 = V3(3.9 * std::sin(x * pi / 180), 0, -vn);
    } else if (test == 5) {  // steel, v_n = 5 m/s, v_t = 0.1..70 m/s; normalised by mu v_n
      name = "x = v_t/(mu v_n); y1 = v_t'/(mu v_n); y2 = R omega'/(mu v_n)";
      c.body1 = material(2.08e11, 0.3, 7850, 1.0, 0.3);
      c.body2 = c.body1, c.body2.youngs_modulus = INFINITY;
      c.r1 = 1e-5, c.wall = true;
      vn = 5.0;
      const double vt = 0.1 * std::pow(700.0, double(k) / (o.points - 1));
      c.v1 = V3(vt, 0, -vn);
      x = vt / (0.3 * vn);
    } else if (test == 6) {  // Al alloy on a plane, v_n = 0.2 m/s, spin so that tan θ = ωR/v_n
      name =
          "x = omega R / v_n (tan of the incident angle at the contact point); y1 = omega' R / "
          "v_n; y2 = v_t'/v_n";
      c.body1 = material(7.0e10, 0.33, 2700, 0.5, 0.4);
      c.body2 = c.body1, c.body2.youngs_modulus = INFINITY;
      c.r1 = 0.1, c.wall = true;
      vn = 0.2;
      x = 0.1 + 9.9 * k / (o.points - 1);
      c.v1 = V3(0, 0, -vn), c.w1 = V3(0, -x * vn / c.r1, 0);
    } else if (test == 7) {  // two identical Al spheres, 0.2 m/s each, same spin 0.175..22 rad/s
      name = "x = omega (rad/s); y1 = omega' (rad/s); y2 = v_t' (m/s) of sphere 1";
      c.body1 = material(7.0e10, 0.33, 2700, 0.5, 0.4);
      c.body2 = c.body1;
      c.r1 = c.r2 = 0.1;
      vn = 0.4;
      x = 0.175 * std::pow(22 / 0.175, double(k) / (o.points - 1));
      c.v1 = V3(0, 0, -0.2), c.v2 = V3(0, 0, 0.2), c.w1 = c.w2 = V3(0, x, 0);
    } else {  // test 8: Al sphere on a 5x larger sphere of effectively infinite mass
      name = "x = omega R / v_n; y1 = v_t'/v_n' (recoil); y2 = omega' R / v_n";
      c.body1 = material(7.0e10, 0.33, 2700, 0.5, 0.4);
      c.body2 = c.body1;
      c.r1 = 0.1, c.r2 = 0.5, c.mass2 = 1e9;
      vn = 0.2;
      x = 0.1 + 9.9 * k / (o.points - 1);
      c.v1 = V3(0, 0, -vn), c.w1 = V3(0, -x * vn / c.r1, 0);
    }
    const auto r = run(c, o, vn);
    const double en = test == 7 ? (r.v1[2] - r.v2[2]) / vn : r.v1[2] / vn;
    const double mu = c.body1.friction, R = c.r1;
    if (test == 4) {
      const double vt = c.v1[0];
      y1 = r.v1[0] / vt, y2 = r.w1[1];
      y1s = 1 - mu * (1 + en) * vn / vt, y2s = 2.5 * mu * (1 + en) * vn / R;
    } else if (test == 5) {
      y1 = r.v1[0] / (mu * vn), y2 = R * r.w1[1] / (mu * vn);
      y1s = x - (1 + en), y2s = 2.5 * (1 + en);
    } else if (test == 6 || test == 8) {
      y1 = test == 6 ? r.w1[1] * R / vn : r.v1[0] / r.v1[2];
      y2 = test == 6 ? r.v1[0] / vn : r.w1[1] * R / vn;
      // sliding: the contact point slips at +x v_n, so friction drives v_t' = −mu (1+e) v_n
      // and spins the sphere down by 2.5 mu (1+e) v_n / R
      const double dvt = mu * (1 + en) * vn;
      y1s = test == 6 ? -x + 2.5 * dvt / vn : -dvt / (en * vn);
      y2s = test == 6 ? -dvt / vn : -x + 2.5 * dvt / vn;
    } else {
      y1 = r.w1[1], y2 = r.v1[0];
      const double jn = r.m1 * (1 + en) * 0.2;  // m* (1+e) v_rel with m* = m/2, v_rel = 0.4
      y1s = x - mu * jn * R / r.i1, y2s = mu * jn / r.m1;  // relative slip −2ωR: push +x
    }
    w.row({x, r.v1[0], r.v1[2], r.w1[1], y1, y2, y1s, y2s});
  }
  j["columns"] = name;
  return j;
}
}  // namespace

int main(int argc, char** argv) {
  return io::run_main([&] {
    Options o;
    io::CommandLine cli("impact", "Chung & Ooi (2011) DEM impact benchmarks, tests 1-8");
    cli.option("--test", o.test, "test number 1-8, or 0 for all");
    cli.choice("--law", o.law, {"hertz", "hooke"},
               "contact law: Hertz-Mindlin + Tsuji (no attraction), or Hooke + restitution + "
               "linear tangential spring (stiffness matched to the Hertz peak overlap)");
    cli.option("--out", o.out, "output folder");
    cli.option("--points", o.points, "points per sweep (tests 3-8)");
    cli.option("--steps-per-contact", o.steps_per_contact, "time steps per Hertz contact time");
    if (!cli.parse(argc, argv)) return 0;
    require(o.test >= 0 && o.test <= 8, "--test = ", o.test, " must be in [0, 8]");
    require(o.points >= 2, "--points = ", o.points, " must be >= 2");
    require(o.steps_per_contact >= 20, "--steps-per-contact = ", o.steps_per_contact,
            " must be >= 20 (the step guard warns below 20 steps per contact)");
    std::filesystem::create_directories(o.out);
    io::Json summary = io::Json::object();
    summary["law"] = o.law;
    summary["steps_per_contact"] = o.steps_per_contact;
    for (int t = 1; t <= 8; ++t) {
      if (o.test != 0 && o.test != t) continue;
      std::cout << "test " << t << "..." << std::endl;
      io::Json r = t <= 2 ? normal_elastic(t, o) : t == 3 ? restitution_sweep(o) : oblique(t, o);
      summary["test" + std::to_string(t)] = r;
    }
    io::write_json(o.out + "/summary.json", summary);
    std::cout << summary.dump(2) << "\n";
    return 0;
  });
}
