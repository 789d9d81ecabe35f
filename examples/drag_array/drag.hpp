#pragma once
// drag_array's case, shared by its translation units: the options, the run of one policy set, and
// one entry per scheme family (scheme_*.cpp), so that the families compile in parallel.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <utility>

#include "../common/policy_dispatch.hpp"
#include "lbdem/coupling/periodic_array.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/lbm.hpp"
#include "random_array.hpp"

namespace lbdem::examples::drag_array {
using lattice::D3Q19;

struct Options {
  double phi = 0.125;
  double cells_per_diameter = 8;
  long cells = 0;
  double tau = 1.0;
  double u = 1e-3;
  std::string scheme = "paper", weighting = "tau", coverage = "planecut", collision = "bgk";
  std::string real = "double", out = "drag_array_out";
  long max_steps = 200000;
  double tolerance = 1e-7;
  std::string packing = "cubic";  ///< cubic (Zick & Homsy) or random (van der Hoef et al.)
  long spheres = 54;              ///< random: spheres in the cube
  unsigned seed = 1;              ///< random: the centres' seed
};

// Zick & Homsy 1982 Table 2, dilute rows (tests/data/zick_homsy_drag_dilute.csv).
inline double zick_homsy_K(double phi) {
  if (std::abs(phi - 0.027) < 1e-9) return 2.008;
  if (std::abs(phi - 0.064) < 1e-9) return 2.81;
  if (std::abs(phi - 0.125) < 1e-9) return 4.292;
  return 0;
}

/// van der Hoef, Beetstra & Kuipers 2005 (J. Fluid Mech. 528:233), eq. (42): the fit to their
/// lattice-Boltzmann drag of random arrays, F = F_d / (3 π μ d U) with F_d = (1 − φ) × the total
/// force per sphere and U superficial, within ±3 % of their data for φ ≤ 0.6.
inline double van_der_hoef_F(double phi) {
  return 10 * phi / ((1 - phi) * (1 - phi)) + (1 - phi) * (1 - phi) * (1 + 1.5 * std::sqrt(phi));
}

/// The case of the options: the period, the radius, the centres of a random array, the drive
/// that gives about the target velocity from the expected K.
inline coupling::ArrayDragCase make_case(const Options& o) {
  coupling::ArrayDragCase c;
  c.tau = o.tau;
  c.max_steps = o.max_steps;
  c.steady_tolerance = o.tolerance;
  const double ball = 4.0 / 3.0 * std::numbers::pi;
  double K_guess = 0;
  if (o.packing == "random") {
    const double a = o.cells_per_diameter / 2;
    c.cells = o.cells > 0
                  ? o.cells
                  : std::max(4L, std::lround(std::cbrt(o.spheres * ball * a * a * a / o.phi)));
    const double L = double(c.cells);
    c.radius = std::cbrt(o.phi * L * L * L / (o.spheres * ball));  // φ exactly
    const RandomArray arr = random_array(int(o.spheres), L, c.radius, o.seed);
    c.centres = arr.centres;
    K_guess = van_der_hoef_F(o.phi) / (1 - o.phi);
  } else {
    const double chi = std::cbrt(o.phi / (std::numbers::pi / 6));  // 2a/L
    c.cells = o.cells > 0 ? o.cells : std::max(4L, std::lround(o.cells_per_diameter / chi));
    c.radius = chi * double(c.cells) / 2;
    K_guess = zick_homsy_K(o.phi) > 0 ? zick_homsy_K(o.phi) : 1 / (1 - 1.76 * chi / 2);
  }
  const double spheres = c.centres.empty() ? 1.0 : double(c.centres.size());
  c.body_force = o.u * 6 * std::numbers::pi * (o.tau - 0.5) / 3 * c.radius * K_guess * spheres /
                 std::pow(double(c.cells), 3);
  return c;
}

/// Prints the result and writes summary.json; the exit code.
inline int report(const Options& o, const coupling::ArrayDragCase& c,
                  const coupling::ArrayDragResult& r, double wall, io::Json summary) {
  const double n = std::pow(double(c.cells), 3);
  const bool random = !c.centres.empty();
  const double ref = random ? 0 : zick_homsy_K(o.phi);
  std::cout << "phi " << o.phi << "  L " << c.cells << "  2a " << 2 * c.radius << " cells  K "
            << r.K;
  if (ref > 0)
    std::cout << "  (Zick & Homsy " << ref << ", error " << 100 * (r.K / ref - 1) << " %)";
  if (random) {
    const double F = (1 - o.phi) * r.K, F_ref = van_der_hoef_F(o.phi);
    std::cout << "  spheres " << c.centres.size() << "  F " << F << "  (van der Hoef et al. fit "
              << F_ref << ", error " << 100 * (F / F_ref - 1) << " %)";
    summary["spheres"] = double(c.centres.size());
    summary["seed"] = double(o.seed);
    summary["F_drag"] = F;
    summary["F_van_der_hoef_fit"] = F_ref;
    summary["relative_error"] = F / F_ref - 1;
  }
  std::cout << "  steps " << r.steps << (r.converged ? "" : " (not converged)") << "  " << wall
            << " s\n";
  summary["packing"] = o.packing;
  summary["cells"] = double(c.cells);
  summary["radius_cells"] = c.radius;
  summary["cells_per_diameter_actual"] = 2 * c.radius;
  summary["body_force"] = c.body_force;
  summary["K"] = r.K;
  summary["U"] = r.U;
  summary["reynolds"] = r.U * 2 * c.radius / ((o.tau - 0.5) / 3);
  summary["force_psm"] = r.force_psm;
  summary["force_fluid_drive"] = r.force_fluid;
  summary["covered_volume_cells"] = r.covered_volume;
  summary["nominal_volume_cells"] = (random ? double(c.centres.size()) : 1.0) * 4.0 / 3 *
                                    std::numbers::pi * std::pow(c.radius, 3);
  if (ref > 0) {
    summary["K_zick_homsy"] = ref;
    summary["relative_error"] = r.K / ref - 1;
  }
  summary["steps"] = double(r.steps);
  summary["converged"] = r.converged;
  summary["wall_s"] = wall;
  summary["mlups"] = n * double(r.steps) / wall / 1e6;
  io::write_json(std::filesystem::path(o.out) / "summary.json", summary);
  return r.converged ? 0 : 1;
}

template <class T, class Collision, class Scheme, class Forcing = lbm::GuoForce<T, 3>,
          class Limiter = lbm::NoLimiter>
int run(const Options& o, io::Json summary, Collision collision) {
  coupling::ArrayDragCase c = make_case(o);
  std::filesystem::create_directories(o.out);
  io::CsvWriter csv(std::filesystem::path(o.out) / "drag_array.csv", {"steps", "U", "K"});
  const double mu = (o.tau - 0.5) / 3;
  const double drive = c.body_force * std::pow(double(c.cells), 3) /
                       (c.centres.empty() ? 1.0 : double(c.centres.size()));  // per sphere
  c.progress = [&](long steps, double U) {
    csv.row({double(steps), U, drive / (6 * std::numbers::pi * mu * c.radius * U)});
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto r =
      coupling::periodic_array_drag<D3Q19, T, Collision, Scheme, Forcing, Limiter>(c, collision);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report(o, c, r, wall, std::move(summary));
}

/// A PSM solid operator, with the --real, --collision, --weighting and --coverage choices.
template <class Solid>
int run_psm(const Options& o, const io::Json& s) {
  return with_real(o.real, [&]<class T>() {
    return with_collision(o.collision, [&]<template <class, class> class Col>() {
      using C = Col<D3Q19, T>;
      using namespace coupling;
      const C col(o.tau);
      auto weight = [&]<class Est>() {
        if (o.weighting == "tau") return run<T, C, Psm<Est, WeightTau, Solid>>(o, s, col);
        return run<T, C, Psm<Est, WeightLinear, Solid>>(o, s, col);
      };
      if (o.coverage == "edge") return weight.template operator()<EdgeLength>();
      return weight.template operator()<PlaneCut>();
    });
  });
}

int run_nt(const Options& o, const io::Json& s);             // SolidNobleTorczynski
int run_superposition(const Options& o, const io::Json& s);  // SolidSuperposition
int run_mechsys(const Options& o, const io::Json& s);        // SolidMechSys
int run_bb(const Options& o, const io::Json& s);             // bounce-back, Wen's or Ladd's force
int run_paper(const Options& o, const io::Json& s);          // solver::PaperModel

}  // namespace lbdem::examples::drag_array
