#pragma once
// settling_sphere's case, shared by its translation units: the options, ten Cate et al.'s data,
// the box and periodic runs of one policy set, and one entry per scheme family (scheme_*.cpp),
// so that the families compile in parallel.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>

#include "../common/policy_dispatch.hpp"
#include "lbdem/io/cli.hpp"  // exit codes
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"
#include "lbdem/solver/periodic_settling.hpp"

namespace lbdem::examples::settling_sphere {
using lattice::D3Q19;

struct Options {
  std::string case_name = "E1";
  double rho_f = 0, mu_f = 0;  // 0: from the case
  double rho_s = 1120, diameter = 0.015, release_bottom = 0.12;
  double box_x = 0.1, box_y = 0.1, box_z = 0.16, gravity = 9.81;
  double cells_per_diameter = 8, u_lattice = 0.04, tau = 0;
  double end_time = 0, stiffness = 1e3, restitution = 0.5;
  long dem_substeps = 0, output_every = 10;
  double added_mass = 0, min_density_ratio = -1, initial_velocity = 0;
  bool allow_unstable_coupling = false;
  std::string geometry = "box";
  long period_cells = 16, steps = 3000;  // periodic geometry
  double target_speed = 2e-3;
  std::string scheme = "nt", weighting = "linear", collision = "bgk", real = "double";
  std::string out = "settling_sphere_out";
};

struct CaseData {
  double rho_f, mu_f, u_inf, u_max;  ///< u_max: the maximum velocity measured in the box
};
// Table I (fluid, u_inf) and Table II (measured u_max / u_inf) of ten Cate et al. 2002
// (tests/data/tencate_cases.csv, tests/data/tencate_measured_umax.csv).
inline CaseData ten_cate(const std::string& c) {
  if (c == "E1") return {970, 0.373, 0.038, 0.947 * 0.038};
  if (c == "E2") return {965, 0.212, 0.060, 0.953 * 0.060};
  if (c == "E3") return {962, 0.113, 0.091, 0.959 * 0.091};
  return {960, 0.058, 0.128, 0.955 * 0.128};  // E4
}

template <class M, class MakeCollision>
int run(const Options& o, io::Json summary, MakeCollision make_collision) {
  using T = typename M::real;
  const CaseData cd = ten_cate(o.case_name);
  const double rho_f = o.rho_f > 0 ? o.rho_f : cd.rho_f;
  const double mu_f = o.mu_f > 0 ? o.mu_f : cd.mu_f;
  const double nu = mu_f / rho_f;
  const double dx = o.diameter / o.cells_per_diameter;
  const index_t nx = std::lround(o.box_x / dx), ny = std::lround(o.box_y / dx),
                nz = std::lround(o.box_z / dx);
  // Time step from the target lattice speed of the unbounded terminal velocity, or from tau.
  double dt = o.u_lattice * dx / cd.u_inf;
  if (o.tau > 0) dt = (o.tau - 0.5) / 3 * dx * dx / nu;
  const double tau = 0.5 + 3 * nu * dt / (dx * dx);
  require(tau > 0.5, "tau = ", tau, " must be > 0.5");

  dem::Domain<T, 3> box;
  box.lo = Vec<T, 3>::Zero();
  box.hi = Vec<T, 3>(T(double(nx) * dx), T(double(ny) * dx), T(double(nz) * dx));
  lbm::Domain<3> fd;
  fd.size = {nx, ny, nz};
  for (int f = 0; f < 6; ++f) fd.set(lbm::Face(f), lbm::FaceCondition::no_slip());
  solver::Solver<M> s(box, fd, {dx, dt, rho_f}, make_collision(tau));
  dem::Material<T> mat;
  mat.density = T(o.rho_s);
  mat.stiffness = T(o.stiffness);
  mat.restitution = T(o.restitution);
  mat.tangential_damping_ratio = T(1);
  const int m = s.dem().add_material(mat);
  s.dem().add_box(box.lo, box.hi, m);
  const double r = o.diameter / 2;
  s.dem().add_particle(Vec<T, 3>(box.hi[0] / 2, box.hi[1] / 2, T(o.release_bottom + r)),
                       Vec<T, 3>::Zero(), T(r), m);
  s.gravity = Vec<T, 3>(0, 0, T(-o.gravity));
  s.settings.dem_substeps = o.dem_substeps;
  s.settings.added_mass_coefficient = o.added_mass;
  s.settings.allow_unstable_coupling = o.allow_unstable_coupling;
  if (o.min_density_ratio >= 0)
    s.settings.min_density_ratio = s.settings.min_density_ratio_added_mass = o.min_density_ratio;
  // A light sphere rises: velocities are reported along the buoyant weight (sgn = −1: up).
  const double sgn = o.rho_s >= rho_f ? 1.0 : -1.0;
  s.dem().particles.set_velocity(0, Vec<T, 3>(0, 0, T(-sgn * o.initial_velocity)));
  s.initialize();

  const double end = o.end_time > 0 ? o.end_time : 1.5 * o.release_bottom / cd.u_inf;
  const long steps = std::lround(end / dt);
  std::filesystem::create_directories(o.out);
  io::CsvWriter csv(std::filesystem::path(o.out) / "settling_sphere.csv",
                    {"t_s", "z_centre_m", "gap_m", "u_z_m_s", "re"});
  // The maximum counts only states the fluid's monitor has passed (every `every` steps): a run
  // that stops reports what came before the failure, never a diverged velocity.
  double u_max = 0, t_max = 0, u_pending = 0, t_pending = 0, u_gap3 = -1;
  const long every = std::max(1L, long(s.fluid().monitor().every));
  const auto t0 = std::chrono::steady_clock::now();
  long done = 0;
  std::string failure;
  try {
    for (; done < steps; ++done) {
      s.step();
      const auto& P = s.dem().particles;
      const double z = double(P.x[2][0]), u = -sgn * double(P.v[2][0]);
      const double gap = sgn > 0 ? z - r : double(box.hi[2]) - z - r;
      if (u > u_pending) u_pending = u, t_pending = s.time();
      if (u_gap3 < 0 && gap < 3 * o.diameter) u_gap3 = u;  // the floor slows it only closer
      if (done % o.output_every == 0) csv.row({s.time(), z, gap, u, rho_f * u * o.diameter / mu_f});
      // A particle faster than the lattice's sound speed has diverged (the fluid's own monitor
      // checks only every few steps, and the sphere may reach a wall first).
      if (std::abs(double(P.v[2][0])) * dt / dx > 0.3) {
        failure = message("diverged: particle lattice speed ",
                          std::abs(double(P.v[2][0])) * dt / dx, " above 0.3 at step ", done + 1);
        std::cerr << "unstable: " << failure << "\n";
        ++done;
        break;
      }
      const bool checked = (done + 1) % every == 0;
      if (checked && u_pending > u_max) u_max = u_pending, t_max = t_pending;
      if (gap < 0.05 * o.diameter) {  // touching the floor (ceiling): the record ends
        if (u_pending > u_max) u_max = u_pending, t_max = t_pending;
        break;
      }
    }
    if (failure.empty() && u_pending > u_max) u_max = u_pending, t_max = t_pending;
  } catch (const StabilityError& e) {
    failure = e.what();
    std::cerr << "unstable: " << failure << "\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << o.case_name << ": " << nx << " x " << ny << " x " << nz << " cells, tau " << tau
            << ", " << s.dem_substeps() << " DEM sub-steps; ";
  if (failure.empty())
    std::cout << "max settling velocity " << u_max << " m/s at t = " << t_max << " s (measured "
              << cd.u_max << ": " << 100 * (u_max / cd.u_max - 1) << " %; u_inf " << cd.u_inf
              << "), ";
  else
    std::cout << "STOPPED at step " << done << " (no result; " << u_max
              << " m/s before the last state the monitor passed), ";
  std::cout << done << " steps, " << wall << " s\n";
  summary["stable"] = failure.empty();
  summary["completed"] = failure.empty();
  summary["failure"] = failure;
  summary["direction"] = sgn > 0 ? "settling" : "rising";
  summary["rho_f"] = rho_f;
  summary["mu_f"] = mu_f;
  summary["dx_m"] = dx;
  summary["dt_s"] = dt;
  summary["tau"] = tau;
  summary["cells"] = io::Json::object();
  summary["cells"]["x"] = double(nx);
  summary["cells"]["y"] = double(ny);
  summary["cells"]["z"] = double(nz);
  summary["dem_substeps"] = double(s.dem_substeps());
  summary["u_inf_unbounded_m_s"] = cd.u_inf;
  summary["u_max_measured_m_s"] = cd.u_max;
  summary["u_max_reference"] = "ten Cate et al. 2002, Table II (measured maximum in the box)";
  if (failure.empty()) {
    summary["u_max_m_s"] = u_max;
    summary["t_u_max_s"] = t_max;
    summary["u_max_over_u_inf"] = u_max / cd.u_inf;
    summary["u_max_error_vs_measured"] = u_max / cd.u_max - 1;
    summary["re_max"] = rho_f * u_max * o.diameter / mu_f;
    // the speed as the gap to the floor passes 3 d, over the maximum: near 1 if the sphere
    // reached a terminal velocity before the floor slowed it (-1: never that close)
    summary["u_at_gap_3d_over_u_max"] = u_gap3 > 0 ? u_gap3 / u_max : -1.0;
  } else {  // no result: what the record held up to the last state the monitor passed
    summary["u_max_before_stop_m_s"] = u_max;
    summary["t_u_max_before_stop_s"] = t_max;
    summary["stopped_at_step"] = double(done);
  }
  if constexpr (solver::limiter_of<M>::active) {
    io::Json lim = io::Json::object();
    lim["limited_cell_steps"] = double(s.limiter_total().cells);
    lim["limited_fraction"] =
        double(s.limiter_total().cells) / (double(nx * ny * nz) * std::max(1.0, double(done)));
    lim["momentum_lost_Ns"] = double(s.limiter_total().momentum.norm());
    summary["limiter"] = lim;
  }
  summary["steps"] = double(done);
  summary["wall_s"] = wall;
  summary["mlups"] = double(nx * ny * nz) * double(done) / wall / 1e6;
  io::write_json(std::filesystem::path(o.out) / "summary.json", summary);
  return failure.empty() ? 0 : int(io::exit_stability_error);
}

// Periodic cube (lattice units): steady K for the density ratio rho_s / rho_f.
template <class T, class Collision, class Scheme>
int run_periodic(const Options& o, io::Json summary) {
  const CaseData cd = ten_cate(o.case_name);
  solver::PeriodicSettlingCase c;
  c.cells = o.period_cells;
  c.radius = o.cells_per_diameter / 2;
  c.tau = o.tau > 0 ? o.tau : 1.0;
  c.density_ratio = o.rho_s / (o.rho_f > 0 ? o.rho_f : cd.rho_f);
  c.target_speed = o.target_speed;
  c.steps = o.steps;
  c.average_over = std::min(200L, o.steps - o.steps % 2);
  c.added_mass_coefficient = o.added_mass;
  c.min_density_ratio = o.min_density_ratio;
  std::filesystem::create_directories(o.out);
  io::CsvWriter csv(std::filesystem::path(o.out) / "settling_sphere.csv",
                    {"step", "v_particle", "U_relative"});
  c.progress = [&](long step, double v, double U) { csv.row({double(step), v, U}); };
  const auto t0 = std::chrono::steady_clock::now();
  const auto res = solver::periodic_settling<Collision, Scheme, T>(c);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "periodic " << c.cells << "^3, 2a = " << 2 * c.radius << " cells, phi " << res.phi
            << ", rho_s/rho_f " << c.density_ratio << ", C_m " << c.added_mass_coefficient << ": "
            << (res.stable ? "stable" : "UNSTABLE (" + res.failure + ")") << ", K " << res.K
            << ", U " << res.U << ", steady to " << res.change << ", " << res.steps << " steps, "
            << wall << " s\n";
  summary["density_ratio"] = c.density_ratio;
  summary["period_cells"] = double(c.cells);
  summary["tau"] = c.tau;
  summary["phi"] = res.phi;
  summary["stable"] = res.stable;
  summary["failure"] = res.failure;
  summary["K"] = res.K;
  summary["U_relative"] = res.U;
  summary["v_particle"] = res.v_particle;
  summary["K_change_last_window"] = res.change;
  summary["momentum_drift_over_U"] = res.drift;
  summary["decay"] = res.decay;
  summary["max_particle_speed"] = res.max_speed;
  summary["steps"] = double(res.steps);
  summary["wall_s"] = wall;
  summary["mlups"] = double(c.cells * c.cells * c.cells) * double(res.steps) / wall / 1e6;
  summary["reference"] =
      "Zick & Homsy 1982, J. Fluid Mech. 115:13, Table 2 (K = 2.81 at phi = 0.064)";
  io::write_json(std::filesystem::path(o.out) / "summary.json", summary);
  return res.stable ? 0 : int(io::exit_stability_error);
}

template <class T, class C, class Scheme>
int dispatch(const Options& o, io::Json s) {
  if (o.geometry == "periodic") return run_periodic<T, C, Scheme>(o, s);
  using M = solver::Model<T, D3Q19, C, lbm::AA, dem::PaperLaw, Scheme>;
  return run<M>(o, s, [](double tau) { return C(tau); });
}

/// Every --real and --collision choice of a scheme family: f<T, C>() with C = Col<D3Q19, T>.
template <class F>
int with_real_and_collision(const Options& o, F&& f) {
  return with_real(o.real, [&]<class T>() {
    return with_collision(o.collision, [&]<template <class, class> class Col>() {
      return f.template operator()<T, Col<D3Q19, T>>();
    });
  });
}

int run_nt(const Options& o, const io::Json& s);             // PSM, Noble–Torczynski
int run_superposition(const Options& o, const io::Json& s);  // PSM, superposition
int run_bb(const Options& o, const io::Json& s);             // bounce-back, Wen's or Ladd's force
int run_paper(const Options& o, const io::Json& s);          // solver::PaperModel

}  // namespace lbdem::examples::settling_sphere
