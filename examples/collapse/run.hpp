#pragma once
// The collapse driver's run: the scene, the solver of one model, the time loop and its outputs
// (see main.cpp). Instantiated once per coupling scheme, in scheme_*.cpp.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "../common/column_options.hpp"
#include "lbdem/cg/snapshot.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/io/cli.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/io/progress.hpp"
#include "lbdem/io/vtk.hpp"
#include "lbdem/lattice.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/scenes/column_collapse.hpp"
#include "lbdem/solver.hpp"
#include "lbdem/units.hpp"

namespace lbdem::examples::collapse {

namespace dem = lbdem::dem;
namespace io = lbdem::io;
namespace lbm = lbdem::lbm;
namespace solver = lbdem::solver;
namespace coupling = lbdem::coupling;
using lbdem::index_t;

struct Run {
  int dim = 2;
  double cells_per_diameter = 7;  // the smallest grain (r − 10 %) keeps 6 cells
  double tau = 0;                 // 0: from --u-lattice
  double u_lattice = 0.1;         // lattice speed of the free-fall scale sqrt(g H_i)
  double viscosity = 0.05;        // dynamic, Pa s: the paper's most viscous case, 0.5 g/(cm s)
  double fluid_density = 1000;
  std::string collision = "bgk";
  std::string scheme = "psm";
  double smagorinsky = 0.0;
  double hydro_radius = 0;  // fluid radius / contact radius; 0: 0.8 in 2D, 1 in 3D
  double t_end = 0.5;
  double csv_every = 0.005;
  double vtk_every = 0.05;
  double snapshot_every = 0;  // particle + contact CSV snapshots for lbdem-cg (0: none)
  std::string out = "out/collapse";
};

/// Particles and contacts in the cg snapshot format (docs/guide-cg.md): forces on i, branch
/// vectors from the contact point to the centres, j = −1 for a wall.
template <class Sol>
void write_cg_snapshot(Sol& s, const std::string& dir, int index, io::CsvWriter& series) {
  constexpr int D = Sol::D;
  const auto& p = s.dem().particles;
  lbdem::cg::Snapshot<D> snap;
  snap.t = s.time();
  for (int a = 0; a < D; ++a) snap.x[a] = p.x[std::size_t(a)], snap.v[a] = p.v[std::size_t(a)];
  snap.r = p.radius, snap.m = p.mass;
  dem::ContactView<double, D> cv;
  s.dem().export_contacts(cv);
  snap.has_branches = true;
  for (index_t k = 0; k < cv.size(); ++k) {
    const auto u = std::size_t(k);
    snap.ci.push_back(cv.i[u]), snap.cj.push_back(cv.j[u]);
    for (int a = 0; a < D; ++a) {
      snap.cp[a].push_back(cv.point[u][a]);
      snap.f[a].push_back(cv.f_normal[u][a] + cv.f_tangential[u][a]);
      snap.bi[a].push_back(-cv.branch_i[u][a]);
      snap.bj[a].push_back(-cv.branch_j[u][a]);
    }
  }
  char pn[64], cn[64];
  std::snprintf(pn, sizeof pn, "particles_%04d.csv", index);
  std::snprintf(cn, sizeof cn, "contacts_%04d.csv", index);
  lbdem::cg::write_snapshot(snap, dir + "/" + pn, dir + "/" + cn);
  series.row({snap.t, std::string(pn), std::string(cn)});
}

template <class Sol>
void write_particles(Sol& s, const std::string& path, std::vector<double>& ids) {
  constexpr int D = Sol::D;
  const auto& p = s.dem().particles;
  const auto n = p.size();
  ids.resize(std::size_t(n));
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = double(i);
  io::PolyData pd(n);
  const double* none = nullptr;
  pd.points({p.x[0].data(), p.x[1].data(), D == 3 ? p.x[std::size_t(D - 1)].data() : none});
  pd.scalar("radius", p.radius.data());
  pd.vector("velocity",
            {p.v[0].data(), p.v[1].data(), D == 3 ? p.v[std::size_t(D - 1)].data() : none});
  pd.scalar("id", ids.data());
  pd.write(path, {});
}

template <class Sol>
void write_fluid(Sol& s, const std::string& path) {
  constexpr int D = Sol::D;
  auto& f = s.fluid();
  const auto& g = f.grid();
  const index_t nx = g.size(0), ny = g.size(1), nz = D == 3 ? g.size(2) : 1;
  const auto n = std::size_t(nx * ny * nz);
  std::vector<double> p(n), ux(n), uy(n), uz(n);
  const double vs = s.units().dx / s.units().dt;
  const double ps = s.units().rho * vs * vs / 3.0;  // p' = cs² (ρ − 1) in lattice units
  std::size_t k = 0;
  for (index_t z = 0; z < nz; ++z)
    for (index_t y = 0; y < ny; ++y)
      for (index_t x = 0; x < nx; ++x, ++k) {
        const auto c = g.cell(x, y, z);
        if (!f.is_fluid(c)) continue;
        const auto m = f.macro(c);
        p[k] = (double(m.rho) - 1.0) * ps;
        ux[k] = double(m.u[0]) * vs;
        uy[k] = double(m.u[1]) * vs;
        if constexpr (D == 3) uz[k] = double(m.u[2]) * vs;
      }
  const double h = s.units().dx;  // points at the cell centres
  io::ImageData img(io::Centering::point, {nx, ny, nz}, {h / 2, h / 2, D == 3 ? h / 2 : 0.0},
                    {h, h, h});
  img.scalar("pressure", p.data());
  img.vector("velocity", {ux.data(), uy.data(), D == 3 ? uz.data() : nullptr});
  img.write(path, {});
}

/// The shortest Hooke contact time of the column's grains: two of the smallest (r (1 − p)),
/// with the scene's stiffness and restitution (docs/guide-dem.md).
template <int D>
double shortest_contact_time(const dem::ColumnCollapse<double>& c) {
  const double r = c.diameter / 2 * (1 - c.polydispersity);
  const double m_eff = 0.5 * c.density * dem::body_volume<D>(r);
  const double le = std::log(c.restitution);
  const double zeta = -le / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
  return lbdem::units::formula::hooke_contact_time(c.normal_stiffness(D), zeta, m_eff);
}

template <int D, class M, class MakeCollision>
int simulate(dem::ColumnCollapse<double>& c, const Run& r, MakeCollision make_collision) {
  using Sol = solver::Solver<M>;
  constexpr bool one_dem_step = solver::step_order_of<M>::dem_substeps == solver::DemSubsteps::one;
  const auto wall0 = std::chrono::steady_clock::now();

  // Units: Δx from the resolution, Δt from τ and the viscosity.
  const double dx = c.diameter / r.cells_per_diameter;
  lbdem::units::PhysicalInputs in;
  in.dx = dx, in.diameter = c.diameter, in.nu = r.viscosity / r.fluid_density;
  in.rho = r.fluid_density, in.dimension = D;
  in.velocity = std::sqrt(c.gravity * c.column_height());  // free-fall scale: an upper bound
  if (r.tau > 0) {
    in.tau = r.tau;
  } else if (one_dem_step) {
    // One DEM step per fluid step: the fluid steps at the DEM's t_c/20, or finer if the lattice
    // speed asks for it.
    const double dt_dem = shortest_contact_time<D>(c) / 20;
    in.dt = std::min(dt_dem, r.u_lattice * dx / in.velocity);
  } else {
    in.u_lattice = r.u_lattice;
  }
  in.collision = r.collision == "bgk" ? lbdem::units::Collision::bgk : lbdem::units::Collision::trt;
  const lbdem::units::Converter conv(in);

  // The tank, snapped to whole cells so that fluid and particles share one box.
  auto domain = dem::collapse_domain<double, D>(c);
  std::array<index_t, 3> cells{1, 1, 1};
  for (int a = 0; a < D; ++a) {
    cells[std::size_t(a)] = static_cast<index_t>(std::ceil(domain.hi[a] / dx - 1e-9));
    domain.hi[a] = double(cells[std::size_t(a)]) * dx;
  }
  lbm::Domain<D> fd;
  fd.size = cells;
  using F = lbm::Face;
  using FC = lbm::FaceCondition;
  fd.set(F::x_lo, FC::no_slip()).set(F::x_hi, FC::no_slip());
  if constexpr (D == 2) {
    fd.set(F::y_lo, FC::no_slip()).set(F::y_hi, FC::free_slip());  // floor; water surface
  } else {
    fd.set(F::z_lo, FC::no_slip()).set(F::z_hi, FC::free_slip());
    if (c.side_walls) fd.set(F::y_lo, FC::no_slip()).set(F::y_hi, FC::no_slip());  // else periodic
  }
  Sol s(domain, std::move(fd), solver::FluidUnits{dx, conv.dt(), r.fluid_density},
        make_collision(conv.tau()));

  std::cout << "depositing the column (dry)..." << std::endl;
  const auto walls = dem::build_column(s.dem(), c);
  const auto n = s.dem().particles.size();
  lbdem::Vec<double, D> lo = lbdem::Vec<double, D>::Zero(), hi = lo;
  lo[0] = c.diameter, hi[0] = c.column_length - c.diameter;
  if constexpr (D == 3) hi[1] = domain.hi[1];
  lo[D - 1] = c.base_level() + c.diameter;
  hi[D - 1] = c.base_level() + c.column_height() - 2 * c.diameter;
  const double phi0 = dem::solid_fraction(s.dem(), lo, hi);
  s.gravity = -c.gravity * lbdem::Vec<double, D>::Unit(D - 1);
  s.settings.hydrodynamic_radius_ratio = r.hydro_radius > 0 ? r.hydro_radius : (D == 2 ? 0.8 : 1.0);
  s.initialize();
  std::cout << n << " grains, solid fraction " << phi0 << "; fluid " << cells[0] << " x "
            << cells[1] << (D == 3 ? " x " + std::to_string(cells[2]) : std::string())
            << " cells, dx = " << dx << " m, dt = " << conv.dt() << " s, tau = " << conv.tau()
            << ", " << s.dem_substeps() << " DEM sub-steps per fluid step" << std::endl;
  dem::open_gate(s.dem(), walls, c);

  std::filesystem::create_directories(r.out);
  io::CsvWriter front_csv(r.out + "/front.csv", {"t", "front", "height"});
  io::PvdWriter ppvd(r.out + "/particles.pvd"), fpvd(r.out + "/fluid.pvd");
  std::vector<double> ids;
  int frame = 0;
  auto write_frame = [&] {
    if (r.vtk_every <= 0) return;
    char pn[64], fn[64];
    std::snprintf(pn, sizeof pn, "particles_%04d.vtp", frame);
    std::snprintf(fn, sizeof fn, "fluid_%04d.vti", frame);
    ++frame;
    write_particles(s, r.out + "/" + pn, ids);
    write_fluid(s, r.out + "/" + fn);
    ppvd.add(s.time(), r.out + "/" + pn);
    fpvd.add(s.time(), r.out + "/" + fn);
  };
  const auto wall1 = std::chrono::steady_clock::now();
  const long steps = static_cast<long>(std::ceil(r.t_end / s.dt()));
  const long csv_every = std::max(1L, static_cast<long>(std::lround(r.csv_every / s.dt())));
  const long vtk_every =
      r.vtk_every > 0 ? std::max(1L, static_cast<long>(std::lround(r.vtk_every / s.dt()))) : 0;
  const long snap_every =
      r.snapshot_every > 0 ? std::max(1L, static_cast<long>(std::lround(r.snapshot_every / s.dt())))
                           : 0;
  std::optional<io::CsvWriter> series;
  int snap_index = 0;
  if (snap_every > 0) {
    std::filesystem::create_directories(r.out + "/snapshots");
    series.emplace(r.out + "/snapshots/series.csv",
                   std::vector<std::string>{"t", "particles", "contacts"});
  }
  io::ProgressOptions popt;
  popt.cells = double(cells[0] * cells[1] * cells[2]);
  popt.particles = double(n);
  io::Progress progress(steps, popt);
  // The limiter's record (models with a population limiter): per csv interval, the cells it
  // limited and the momentum their updates lost; totals for summary.json.
  constexpr bool limits = lbdem::solver::limiter_of<M>::active;
  std::optional<io::CsvWriter> limiter_csv;
  if constexpr (limits)
    limiter_csv.emplace(
        r.out + "/limiter.csv",
        std::vector<std::string>{"t", "limited_cells_per_step", "momentum_lost_Ns"});
  double lim_cells = 0, lim_max = 0, lim_window = 0;
  lbdem::Vec<double, D> lim_momentum = lbdem::Vec<double, D>::Zero();
  // The last state recorded before a stop: the summary reports that, never a diverged one.
  double front = 0, height = 0, t_front = 0;
  std::string failure;
  long done = 0;
  try {
    for (long k = 0; k <= steps; ++k) {
      if (k % csv_every == 0) {
        std::tie(front, height) = dem::front_and_height(s.dem(), c);
        t_front = s.time();
        front_csv.row({s.time(), front, height});
        if constexpr (limits) {
          limiter_csv->row({s.time(), lim_window / double(k > 0 ? csv_every : 1),
                            double(s.limiter_total().momentum.norm())});
          lim_window = 0;
        }
      }
      if (vtk_every > 0 && k % vtk_every == 0) write_frame();
      if (snap_every > 0 && k % snap_every == 0)
        write_cg_snapshot(s, r.out + "/snapshots", snap_index++, *series);
      if (k == steps) break;
      s.step();
      done = k + 1;
      if constexpr (limits) {
        const auto l = s.limiter_last();
        lim_cells += l.cells, lim_window += l.cells, lim_max = std::max(lim_max, l.cells);
        for (int a = 0; a < D; ++a) lim_momentum[a] += double(l.momentum[a]);
      }
      progress.update(k + 1, s.time());
    }
  } catch (const lbdem::StabilityError& e) {
    failure = e.what();
    std::cerr << "collapse: the run stopped at step " << done + 1 << " (t = " << s.time()
              << " s): " << failure << "\n";
  }
  progress.finish(done, s.time());
  const auto wall2 = std::chrono::steady_clock::now();
  if (failure.empty()) std::tie(front, height) = dem::front_and_height(s.dem(), c);
  const double runout = (front - c.column_length) / c.column_length;
  const double flow_seconds = std::chrono::duration<double>(wall2 - wall1).count();
  const double cell_count = double(cells[0] * cells[1] * cells[2]);

  io::Json j = io::Json::object();
  io::Json inputs = io::Json::object();
  inputs["dim"] = D, inputs["cells_per_diameter"] = r.cells_per_diameter;
  inputs["tau"] = conv.tau(), inputs["u_lattice"] = r.u_lattice, inputs["viscosity"] = r.viscosity;
  inputs["fluid_density"] = r.fluid_density, inputs["collision"] = r.collision;
  inputs["smagorinsky"] = r.smagorinsky,
  inputs["hydrodynamic_radius_ratio"] = s.settings.hydrodynamic_radius_ratio,
  inputs["scheme"] = r.scheme;
  inputs["diameter"] = c.diameter, inputs["polydispersity"] = c.polydispersity;
  inputs["density"] = c.density, inputs["column_length"] = c.column_length;
  inputs["aspect_ratio"] = c.aspect_ratio, inputs["column_height"] = c.column_height();
  inputs["tank_length"] = c.tank_length, inputs["friction"] = c.friction;
  inputs["packing_friction"] = c.packing_friction, inputs["restitution"] = c.restitution;
  inputs["t_end"] = r.t_end, inputs["seed"] = double(c.seed);
  inputs["rough_base"] = c.rough_base, inputs["side_walls"] = c.side_walls;
  j["inputs"] = inputs;
  j["lattice"] = conv.to_json();
  j["fluid_cells"] = cell_count;
  j["grains"] = double(n);
  j["dem_substeps"] = double(s.dem_substeps());
  j["initial_solid_fraction"] = phi0;
  {  // the deposit's core: x in [d, L_f/2], z in [base + d, base + H_f/2] (3D: the whole width)
    lbdem::Vec<double, D> dlo = lo, dhi = hi;
    dlo[0] = c.diameter, dhi[0] = std::max(2 * c.diameter, 0.5 * front);
    dlo[D - 1] = c.base_level() + c.diameter;
    dhi[D - 1] = c.base_level() + std::max(2 * c.diameter, 0.5 * height);
    j["final_solid_fraction"] = dem::solid_fraction(s.dem(), dlo, dhi);
  }
  j["final_front"] = front;
  j["final_height"] = height;
  j["runout"] = runout;
  j["height_ratio"] = height / c.column_height();
  j["completed"] = failure.empty();
  if (!failure.empty()) {
    j["failure"] = failure;
    j["stopped_at_step"] = double(done + 1);
    j["front_recorded_at"] = t_front;  // final_front and final_height are from this time
  }
  if constexpr (limits) {
    io::Json lim = io::Json::object();
    lim["limited_cell_steps"] = lim_cells;
    lim["limited_fraction"] = lim_cells / (cell_count * std::max(1.0, double(done)));
    lim["max_limited_cells_in_a_step"] = lim_max;
    lim["momentum_lost_Ns"] = lim_momentum.norm();
    j["limiter"] = lim;
  }
  j["steps"] = double(done);
  j["wall_seconds_deposition"] = std::chrono::duration<double>(wall1 - wall0).count();
  j["wall_seconds_flow"] = flow_seconds;
  j["mlups"] = cell_count * double(done) / std::max(flow_seconds, 1e-9) / 1e6;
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
              << " cells per step on average (max " << lim_max << "), momentum lost "
              << lim_momentum.norm() << " N s\n";
  return 0;
}

/// A model of the general form: Smagorinsky around `Inner` (C = 0 leaves Inner unchanged),
/// the paper's contact law, coupling `Scheme`.
template <int D, class Inner, class Scheme>
int simulate_with(dem::ColumnCollapse<double>& c, const Run& r) {
  using L = typename Inner::lattice_type;
  using Collision = lbm::Smagorinsky<Inner>;
  using M = solver::Model<double, L, Collision, lbm::AA, dem::paper_law, Scheme>;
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
