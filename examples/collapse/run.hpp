#pragma once
// The collapse driver's run (see main.cpp): the scene, the solver of one model, the time loop and
// its outputs. Instantiated once per coupling scheme, in scheme_*.cpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>

#include "lbdem/io/cli.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/io/progress.hpp"
#include "lbdem/io/series.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/scenes/column_collapse.hpp"
#include "lbdem/solver.hpp"
#include "lbdem/solver/cg_recorder.hpp"
#include "lbdem/solver/cg_views.hpp"
#include "lbdem/solver/output.hpp"
#include "restart.hpp"

namespace lbdem::examples::collapse {

struct Run {
  int dim = 2;
  double cells_per_diameter = 7;  // the smallest grain (r − 10 %) keeps 6 cells
  double tau = 0;                 // 0: from --u-lattice
  double u_lattice = 0.1;         // lattice speed of the free-fall scale sqrt(g H_i)
  double viscosity = 0.05;        // dynamic, Pa s: the paper's most viscous case, 0.5 g/(cm s)
  double fluid_density = 1000;
  std::string collision = "bgk";
  std::string scheme = "paper";
  double smagorinsky = 0.0;
  double hydro_radius = 0;  // fluid radius / contact radius; 0: 0.8 in 2D, 1 in 3D
  double t_end = 0.5;
  double csv_every = 0.005;
  double vtk_every = 0.05;
  double snapshot_every = 0;    // particle + contact CSV snapshots for lbdem-cg (0: none)
  double cg_every = 0.01;       // in-run coarse graining into out/cg (0: none)
  double checkpoint_every = 0;  // out/checkpoint.ckp every this many s of flow (0: none)
  double checkpoint_wall = 0;   // ... and every this many s of wall time (0: none)
  std::string restart;          // a checkpoint to continue from (empty: a fresh run)
  std::vector<std::string> probes;
  std::string out = "out/collapse";
  io::Json inputs;  // the command line's values (summary.json)
  std::vector<std::pair<std::string, std::string>> physics;  // those a restart must repeat
};

/// The shortest Hooke contact time of the column's grains: two of the smallest (r (1 − p)),
/// with the scene's stiffness and restitution.
template <int D>
double shortest_contact_time(const dem::ColumnCollapse<double>& c) {
  const double r = c.diameter / 2 * (1 - c.polydispersity);
  const double le = std::log(c.restitution);
  const double zeta = -le / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
  return units::formula::hooke_contact_time(c.normal_stiffness(D), zeta,
                                            0.5 * c.density * dem::body_volume<D>(r));
}

/// The tank as a physical scene: walls, a floor and a free-slip water surface; in 3D periodic
/// across the slab unless side walls; Δt from the lattice speed of sqrt(g H_i) (or τ), or, with
/// one DEM step per fluid step, from the DEM's t_c/20 if that is finer.
template <int D, bool OneDemStep>
solver::Scene<D> tank(const dem::ColumnCollapse<double>& c, const Run& r) {
  using F = lbm::Face;
  solver::Scene<D> sc;
  const auto box = dem::collapse_domain<double, D>(c);
  for (int a = 0; a < D; ++a) sc.size[std::size_t(a)] = box.hi[a] - box.lo[a];
  sc.walls();
  sc.faces[std::size_t(D == 2 ? F::y_hi : F::z_hi)] = lbm::FaceCondition::free_slip();
  if constexpr (D == 3)
    if (!c.side_walls) sc.periodic(1);
  sc.fluid = {r.fluid_density, r.viscosity};
  sc.diameter = c.diameter, sc.cells_per_diameter = r.cells_per_diameter;
  sc.velocity = std::sqrt(c.gravity * c.column_height());  // free-fall scale: an upper bound
  const double dx = c.diameter / r.cells_per_diameter;
  if (r.tau > 0)
    sc.tau = r.tau;
  else if (OneDemStep)
    sc.dt = std::min(shortest_contact_time<D>(c) / 20, r.u_lattice * dx / sc.velocity);
  else
    sc.u_lattice = r.u_lattice;
  return sc;
}

template <int D, class M, class MakeCollision>
int simulate(dem::ColumnCollapse<double>& c, const Run& r, MakeCollision make_collision) {
  constexpr bool one_dem_step = solver::step_order_of<M>::dem_substeps == solver::DemSubsteps::one;
  constexpr bool limits = solver::limiter_of<M>::active;
  const auto wall0 = std::chrono::steady_clock::now();
  solver::Solver<M> s(tank<D, one_dem_step>(c, r), make_collision);
  const auto& grid = s.fluid().grid();
  const double cells = double(grid.size(0)) * double(grid.size(1)) * (D == 3 ? grid.size(2) : 1);

  std::cout << "depositing the column (dry)..." << std::endl;
  const auto walls = dem::build_column(s.dem(), c);
  const auto n = s.dem().particles.size();
  Vec<double, D> lo = Vec<double, D>::Zero(), hi = lo;  // the column's core
  lo[0] = c.diameter, hi[0] = c.column_length - c.diameter;
  if constexpr (D == 3) hi[1] = s.dem().domain().hi[1];
  lo[D - 1] = c.base_level() + c.diameter;
  hi[D - 1] = c.base_level() + c.column_height() - 2 * c.diameter;
  const double phi0 = dem::solid_fraction(s.dem(), lo, hi);
  s.gravity = -c.gravity * Vec<double, D>::Unit(D - 1);
  s.settings.hydrodynamic_radius_ratio = r.hydro_radius > 0 ? r.hydro_radius : (D == 2 ? 0.8 : 1.0);
  s.initialize();
  std::cout << n << " grains, solid fraction " << phi0 << "; " << cells
            << " fluid cells, dx = " << s.units().dx << " m, dt = " << s.dt()
            << " s, tau = " << s.converter().tau() << ", " << s.dem_substeps()
            << " DEM sub-steps per fluid step" << std::endl;
  dem::open_gate(s.dem(), walls, c);

  // A restart rebuilds the same solver (the deposition is deterministic), then loads the state.
  DriverState ds;
  std::optional<io::CheckpointReader> ckp;  // until the coarse-graining recorder is loaded too
  const long k0 = [&] {
    if (r.restart.empty()) return 0L;
    ckp.emplace(r.restart, checkpoint_kind);
    require(ckp->version() == checkpoint_version, "--restart: '", r.restart, "' has version ",
            ckp->version(), ", this driver reads ", checkpoint_version);
    check_physics_flags(*ckp, r.physics);
    s.load(*ckp, "solver");
    ds.load(*ckp);
    std::cout << "restarting from " << r.restart << " at step " << s.steps() << " (t = " << s.time()
              << " s)" << std::endl;
    return s.steps();
  }();
  const std::string ckp_path = r.out + "/checkpoint.ckp";
  std::string last_checkpoint;  // the last one this run wrote (kept after a failure)

  std::filesystem::create_directories(r.out);
  // A restart into the folder of the saved run continues its files; into a new folder it starts
  // them at the restart time.
  const bool continued = k0 > 0 && std::filesystem::exists(r.out + "/front.csv");
  if (k0 > 0 && !continued) {
    ds.particle_frames.clear(), ds.fluid_frames.clear(), ds.snapshots.clear();
    ds.front_rows = ds.limiter_rows = 0;
  }
  const std::vector<std::string> front_header = {"t", "front", "height"};
  io::CsvWriter front_csv = continued
                                ? io::CsvWriter(r.out + "/front.csv", front_header, ds.front_rows)
                                : io::CsvWriter(r.out + "/front.csv", front_header);
  io::Series particles(r.out, "particles", ".vtp"), fluid(r.out, "fluid", ".vti");
  particles.resume(ds.particle_frames), fluid.resume(ds.fluid_frames);
  std::optional<cg::SnapshotSeries> snaps;  // the input of lbdem-cg --series
  if (r.snapshot_every > 0) {
    snaps.emplace(r.out + "/snapshots");
    snaps->resume(ds.snapshots);
  }
  std::optional<solver::CgRecorder<double, D>> cg;
  if (r.cg_every > 0) {
    solver::CgRecorderOptions o;
    o.out = r.out + "/cg", o.interval = r.cg_every, o.grid.cell = 3 * c.diameter;
    o.rheology.eta_f = r.viscosity, o.rheology.rho_s = c.density, o.probes = r.probes;
    cg.emplace(solver::collapse_scene(c, s.dem().domain()), o);
    // A restart into the saved run's folder continues its series (the same --cg-every); else
    // the recorder starts at the restart.
    if (continued && ckp && ckp->has("cg/interval")) {
      double interval = 0;
      ckp->read("cg/interval", interval);
      if (interval == r.cg_every)
        cg->load(*ckp, "cg");
      else
        warn(message("--restart: --cg-every ", r.cg_every, " differs from the checkpoint's ",
                     interval, ": the coarse graining starts afresh at the restart"));
    }
  }
  ckp.reset();
  std::optional<io::CsvWriter> limiter_csv;  // cells limited per step, momentum lost so far
  if constexpr (limits) {
    const std::vector<std::string> h = {"t", "limited_cells_per_step", "momentum_lost_Ns"};
    if (continued)
      limiter_csv.emplace(r.out + "/limiter.csv", h, ds.limiter_rows);
    else
      limiter_csv.emplace(r.out + "/limiter.csv", h);
  }
  const auto every = [&](double dt) {
    return dt > 0 ? std::max(1L, std::lround(dt / s.dt())) : 0L;
  };
  const long steps = std::lround(std::ceil(r.t_end / s.dt()));
  const long csv_every = every(r.csv_every), vtk_every = every(r.vtk_every);
  const long snap_every = every(r.snapshot_every), ckp_every = every(r.checkpoint_every);
  // The whole state between two steps, written atomically (a kill while writing keeps the last).
  const auto save_checkpoint = [&](const std::string& path) {
    io::CheckpointWriter w(path, checkpoint_kind, checkpoint_version);
    write_physics_flags(w, r.physics);
    s.save(w, "solver");
    if (cg) cg->save(w, "cg");
    // the rows the checkpoint counts must be on disk before it is: a killed run keeps them
    front_csv.flush();
    if (limiter_csv) limiter_csv->flush();
    ds.front_rows = front_csv.rows(), ds.limiter_rows = limiter_csv ? limiter_csv->rows() : 0;
    ds.save(w);
    w.commit();
  };
  io::ProgressOptions popt;
  popt.cells = cells, popt.particles = double(n);
  io::Progress progress(steps, popt);

  // The last state recorded before a stop: the summary reports that, never a diverged one.
  double &front = ds.front, &height = ds.height, &t_front = ds.t_front;
  double &lim_window = ds.lim_window, &lim_cells = ds.lim_cells, &lim_max = ds.lim_max;
  std::string failure, failure_checkpoint;
  long done = k0;
  const auto wall1 = std::chrono::steady_clock::now();
  auto last_wall = wall1;  // the last checkpoint by wall time
  try {
    for (long k = k0; k <= steps; ++k) {
      // A restart's first step k0 had its outputs written before the checkpoint was.
      const bool outputs = k > k0 || !continued;
      if (outputs && k % csv_every == 0) {
        std::tie(front, height) = dem::front_and_height(s.dem(), c);
        t_front = s.time();
        front_csv.row({s.time(), front, height});
        if constexpr (limits)
          limiter_csv->row({s.time(), lim_window / double(k > 0 ? csv_every : 1),
                            s.limiter_total().momentum.norm()});
        lim_window = 0;
      }
      if (outputs && vtk_every > 0 && k % vtk_every == 0) {
        particles.write(s.time(), [&](const auto& p) { solver::write_particles(s, p); });
        fluid.write(s.time(), [&](const auto& p) { solver::write_fluid(s, p); });
        ds.particle_frames.push_back(s.time()), ds.fluid_frames.push_back(s.time());
      }
      if (outputs && snaps && k % snap_every == 0) {
        snaps->write(solver::snapshot_of(s.dem(), s.time()));
        ds.snapshots.push_back(s.time());
      }
      if (outputs && cg) cg->record(s.time(), s.dem());
      if (k == steps) break;
      const auto now = std::chrono::steady_clock::now();
      const bool wall_due =
          r.checkpoint_wall > 0 &&
          std::chrono::duration<double>(now - last_wall).count() >= r.checkpoint_wall;
      if (k > k0 && ((ckp_every > 0 && k % ckp_every == 0) || wall_due)) {
        save_checkpoint(ckp_path);
        last_checkpoint = ckp_path;
        last_wall = now;
      }
      s.step();
      done = k + 1;
      if constexpr (limits) {
        const double l = s.limiter_last().cells;
        lim_cells += l, lim_window += l, lim_max = std::max(lim_max, l);
      }
      progress.update(done, s.time());
    }
  } catch (const StabilityError& e) {
    failure = e.what();
    std::cerr << "collapse: the run stopped at step " << done + 1 << " (t = " << s.time()
              << " s): " << failure << "\n";
    // The state the run stopped in, for inspection (a restart from it diverges again); the
    // last regular checkpoint stays as it was.
    try {
      failure_checkpoint = r.out + "/failure.ckp";
      save_checkpoint(failure_checkpoint);
      std::cerr << "collapse: the state at the failure is in " << failure_checkpoint << "\n";
    } catch (const std::exception& w) {
      failure_checkpoint.clear();
      std::cerr << "collapse: could not write the failure state: " << w.what() << "\n";
    }
    if (!last_checkpoint.empty())
      std::cerr << "collapse: the last good state is in " << last_checkpoint << "\n";
    else if (ckp_every > 0 || k0 > 0)
      std::cerr << "collapse: no checkpoint was written before the failure"
                << (k0 > 0 ? " (this run restarted from " + r.restart + ")" : std::string())
                << "\n";
  }
  progress.finish(done, s.time());
  if (cg) cg->finish();
  const double flow_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall1).count();
  if (failure.empty()) std::tie(front, height) = dem::front_and_height(s.dem(), c);
  const double runout = (front - c.column_length) / c.column_length;

  io::Json j = io::Json::object();
  j["inputs"] = r.inputs;
  j["lattice"] = s.converter().to_json();
  j["fluid_cells"] = cells, j["grains"] = double(n), j["dem_substeps"] = double(s.dem_substeps());
  j["initial_solid_fraction"] = phi0;
  {  // the deposit's core: x in [d, L_f/2], z in [base + d, base + H_f/2] (3D: the whole width)
    Vec<double, D> dlo = lo, dhi = hi;
    dlo[0] = c.diameter, dhi[0] = std::max(2 * c.diameter, 0.5 * front);
    dhi[D - 1] = c.base_level() + std::max(2 * c.diameter, 0.5 * height);
    j["final_solid_fraction"] = dem::solid_fraction(s.dem(), dlo, dhi);
  }
  j["final_front"] = front, j["final_height"] = height, j["runout"] = runout;
  j["height_ratio"] = height / c.column_height();
  j["completed"] = failure.empty();
  if (!failure.empty()) {
    j["failure"] = failure;
    j["stopped_at_step"] = double(done + 1);
    j["front_recorded_at"] = t_front;  // final_front and final_height are from this time
    if (!last_checkpoint.empty()) j["last_checkpoint"] = last_checkpoint;
    if (!failure_checkpoint.empty()) j["failure_checkpoint"] = failure_checkpoint;
  }
  if (k0 > 0) j["restarted_from"] = r.restart, j["restarted_at_step"] = double(k0);
  if constexpr (limits) {
    io::Json lim = io::Json::object();
    lim["limited_cell_steps"] = lim_cells;
    lim["limited_fraction"] = lim_cells / (cells * std::max(1.0, double(done)));
    lim["max_limited_cells_in_a_step"] = lim_max;
    lim["momentum_lost_Ns"] = s.limiter_total().momentum.norm();
    j["limiter"] = lim;
  }
  j["steps"] = double(done);
  j["wall_seconds_deposition"] = std::chrono::duration<double>(wall1 - wall0).count();
  j["wall_seconds_flow"] = flow_seconds;
  j["mlups"] = cells * double(done - k0) / std::max(flow_seconds, 1e-9) / 1e6;
  io::write_json(r.out + "/summary.json", j);
  if (!failure.empty()) {
    std::cout << "stopped; last recorded at t = " << t_front << " s: L_f = " << front
              << " m, H_f = " << height << " m\n";
    return int(io::exit_stability_error);
  }
  std::cout << "t = " << s.time() << " s: L_f = " << front << " m, H_f = " << height
            << " m, run-out (L_f - L_i)/L_i = " << runout << " (" << done << " steps, "
            << flow_seconds << " s, " << j["mlups"].as_double() << " MLUPS)\n";
  if constexpr (limits)
    std::cout << "limiter: " << lim_cells / std::max(1.0, double(done))
              << " cells per step on average (max " << lim_max << ")\n";
  return 0;
}

/// A model of the general form: Smagorinsky around `Inner` (C = 0 leaves Inner unchanged),
/// the paper's contact law, coupling `Scheme`.
template <int D, class Inner, class Scheme>
int simulate_with(dem::ColumnCollapse<double>& c, const Run& r) {
  using Collision = lbm::Smagorinsky<Inner>;
  using M = solver::Model<double, typename Inner::lattice_type, Collision, lbm::AA, dem::PaperLaw,
                          Scheme>;
  return simulate<D, M>(c, r, [&](double tau) { return Collision(Inner(tau), r.smagorinsky); });
}

/// One run with the scheme's model for `r.dim` and `r.collision` (the BGK or TRT fluid).
template <class Scheme>
int simulate_scheme(dem::ColumnCollapse<double>& c, const Run& r) {
  using L2 = lattice::D2Q9;
  using L3 = lattice::D3Q19;
  if (r.dim == 2)
    return r.collision == "bgk" ? simulate_with<2, lbm::BGK<L2, double>, Scheme>(c, r)
                                : simulate_with<2, lbm::TRT<L2, double>, Scheme>(c, r);
  return r.collision == "bgk" ? simulate_with<3, lbm::BGK<L3, double>, Scheme>(c, r)
                              : simulate_with<3, lbm::TRT<L3, double>, Scheme>(c, r);
}

// One translation unit per scheme (scheme_*.cpp), so that they compile in parallel.
int run_psm(dem::ColumnCollapse<double>& c, const Run& r);      // PlaneCut, B = ε, NT
int run_psm_tau(dem::ColumnCollapse<double>& c, const Run& r);  // PlaneCut, B(ε, τ), NT
int run_edge(dem::ColumnCollapse<double>& c, const Run& r);     // EdgeLength, B(ε, τ), NT, one
int run_paper(dem::ColumnCollapse<double>& c, const Run& r);    // solver::PaperModel
int run_bb(dem::ColumnCollapse<double>& c, const Run& r);       // bounce-back, Wen's force

}  // namespace lbdem::examples::collapse
