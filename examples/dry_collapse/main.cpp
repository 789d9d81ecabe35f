// Dry granular column collapse: 2D disks or a 3D slab of spheres periodic across its width.
// Deposits a column (dense: frictionless deposition; loose: --packing-friction 1), trims it to
// H_i = A L_i, removes or lifts the gate and runs until the grains stop. Writes
//   front.csv     t, front, height (the connected deposit's front and its top)
//   summary.json  every input, the initial solid fraction, L_f, H_f, run-out (L_f − L_i)/L_i, cost
//   deposit.csv   the final grains: x, vertical position, radius
//   particles.pvd + particles_NNNN.vtp (radius, velocity, omega, id)
// Example (the paper's column, A = 1.33, as a 3D slab 4 grains wide):
//   dry_collapse --dim 3 --length 0.09 --aspect 1.33 --out out/collapse
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "../common/column_options.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/io/cli.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/io/vtk.hpp"
#include "lbdem/scenes/column_collapse.hpp"

namespace dem = lbdem::dem;
namespace io = lbdem::io;
using lbdem::index_t;

namespace {
struct Run {
  int dim = 2;
  std::string out = "dry_collapse_out";
  double t_end = 0;     // 0: run until the grains stop
  double window = 0.3;  // s: the run stops when the front moved < still d over a window
  double still = 0.05;
  double max_time = 10;      // s: upper bound when running until the grains stop
  double csv_every = 0.005;  // s
  double vtk_every = 0.05;   // s (0: no VTK)
};

template <int D, class Law>
int simulate(const dem::ColumnCollapse<double>& c, const Run& r) {
  using Sys = dem::System<dem::Model<double, D, Law>>;
  Sys s(dem::collapse_domain<double, D>(c));
  s.settings.warn_small_step = c.steps_per_contact < 20;
  const auto clock0 = std::chrono::steady_clock::now();
  std::cout << "depositing the column..." << std::endl;
  const auto walls = dem::build_column(s, c);
  const double h0 = c.column_height();
  const auto n = s.particles.size();
  index_t n_fixed = 0;
  for (index_t i = 0; i < n; ++i) n_fixed += s.particles.fixed(i) ? 1 : 0;
  // solid fraction of the column's core (1 d from walls and floor, 2 d below the top)
  lbdem::Vec<double, D> lo = lbdem::Vec<double, D>::Zero(), hi = lo;
  lo[0] = c.diameter, hi[0] = c.column_length - c.diameter;
  if constexpr (D == 3) hi[1] = s.domain().hi[1];
  lo[D - 1] = c.base_level() + c.diameter, hi[D - 1] = c.base_level() + h0 - 2 * c.diameter;
  const double phi0 = dem::solid_fraction(s, lo, hi);
  std::cout << n - n_fixed << " grains (+ " << n_fixed << " fixed), solid fraction " << phi0
            << std::endl;
  const double dt = s.step_limits().contact_time / c.steps_per_contact;
  dem::open_gate(s, walls, c);
  std::filesystem::create_directories(r.out);
  io::CsvWriter front_csv(r.out + "/front.csv", {"t", "front", "height"});
  io::PvdWriter pvd(r.out + "/particles.pvd");
  std::vector<double> ids(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = double(i);
  int frame = 0;
  double flow_t0 = 0;  // the .pvd times, like front.csv, count from the gate opening
  auto write_vtk = [&] {
    if (r.vtk_every <= 0) return;
    char name[64];
    std::snprintf(name, sizeof name, "particles_%04d.vtp", frame++);
    io::PolyData pd(n);
    const double* z = nullptr;
    const auto& p = s.particles;
    pd.points({p.x[0].data(), p.x[1].data(), D == 3 ? p.x[std::size_t(D - 1)].data() : z});
    pd.scalar("radius", p.radius.data());
    pd.vector("velocity",
              {p.v[0].data(), p.v[1].data(), D == 3 ? p.v[std::size_t(D - 1)].data() : z});
    if constexpr (D == 3)
      pd.vector("omega", {p.w[0].data(), p.w[1].data(), p.w[2].data()});
    else
      pd.scalar("omega", p.w[0].data());
    pd.scalar("id", ids.data());
    pd.write(r.out + "/" + name, {});
    pvd.add(s.time() - flow_t0, r.out + "/" + name);
  };
  const double t0 = s.time();
  flow_t0 = t0;
  double next_vtk = 0;
  const auto clock1 = std::chrono::steady_clock::now();
  const double max_time = r.t_end > 0 ? r.t_end : r.max_time;
  const long steps = dem::run_until_deposited(
      s, c, dt, max_time, r.csv_every,
      [&](double t) {
        const auto [front, height] = dem::front_and_height(s, c);
        front_csv.row({t, front, height});
        if (r.vtk_every > 0 && t >= next_vtk) write_vtk(), next_vtk += r.vtk_every;
      },
      r.t_end > 0 ? 2 * max_time : r.window, r.still);
  const auto clock2 = std::chrono::steady_clock::now();
  write_vtk();
  {  // the final deposit, for other front definitions (scripts/dem/plot_runout.py)
    io::CsvWriter dep(r.out + "/deposit.csv", {"x", "z", "r"});
    const auto& p = s.particles;
    for (std::size_t i = 0; i < std::size_t(n); ++i)
      if (!p.fixed(index_t(i)))
        dep.row({double(p.x[0][i]), double(p.x[std::size_t(D - 1)][i]), double(p.radius[i])});
  }
  const auto [front, height] = dem::front_and_height(s, c);
  const double runout = (front - c.column_length) / c.column_length;
  io::Json j = io::Json::object();
  io::Json in = io::Json::object();
  in["dim"] = D, in["diameter"] = c.diameter, in["polydispersity"] = c.polydispersity;
  in["density"] = c.density, in["column_length"] = c.column_length;
  in["aspect_ratio"] = c.aspect_ratio, in["column_height"] = h0, in["tank_length"] = c.tank_length;
  in["slab_width"] = D == 3 ? s.domain().hi[1] : 0.0, in["friction"] = c.friction;
  in["packing_friction"] = c.packing_friction, in["restitution"] = c.restitution;
  in["stiffness"] = c.normal_stiffness(D), in["gravity"] = c.gravity;
  in["gate_speed"] = c.gate_speed, in["steps_per_contact"] = c.steps_per_contact, in["dt"] = dt;
  in["seed"] = static_cast<double>(c.seed);
  in["rolling_friction"] = c.rolling_friction;
  in["rough_base"] = c.rough_base, in["side_walls"] = c.side_walls;
  j["inputs"] = in;
  j["grains"] = static_cast<double>(n - n_fixed);
  j["fixed_grains"] = static_cast<double>(n_fixed);
  j["initial_solid_fraction"] = phi0;
  j["final_front"] = front;
  j["final_height"] = height;
  j["runout"] = runout;
  j["height_ratio"] = height / h0;
  j["flow_time"] = s.time() - t0;
  j["stopped"] = r.t_end > 0 || s.time() - t0 < r.max_time;
  const double wall_flow = std::chrono::duration<double>(clock2 - clock1).count();
  j["wall_seconds_deposition"] = std::chrono::duration<double>(clock1 - clock0).count();
  j["wall_seconds_flow"] = wall_flow;
  j["particle_steps_per_second"] = double(n) * double(steps) / std::max(wall_flow, 1e-9);
  io::write_json(r.out + "/summary.json", j);
  std::cout << "A = " << c.aspect_ratio << ": L_f = " << front << " m, H_f = " << height
            << " m, run-out = " << runout << " (" << steps << " steps, " << wall_flow << " s)\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  return io::run_main([&] {
    dem::ColumnCollapse<double> c;
    c.column_length = 0.09;
    c.tank_length = 0.38;
    Run r;
    int seed = 1;
    io::CommandLine cli("dry_collapse",
                        "Dry granular column collapse (2D disks or a 3D periodic slab)");
    cli.option("--dim", r.dim, "2 (disks) or 3 (spheres in a slab periodic across y)");
    lbdem::examples::add_column_options(cli, c);
    cli.option("--rolling-friction", c.rolling_friction,
               "SDS rolling friction mu_r (0: the paper's law, no rolling resistance)");
    cli.option("--gate-speed", c.gate_speed, "gate lift speed (m/s); 0 removes it at once");
    cli.option("--steps-per-contact", c.steps_per_contact, "time steps per contact time");
    cli.option("--seed", seed, "random seed of the fill");
    cli.option("--t-end", r.t_end, "flow time to simulate (s); 0: until the grains stop");
    cli.option("--window", r.window, "stop when the front moved less than --still d over this (s)");
    cli.option("--still", r.still, "front motion (diameters) below which the deposit is at rest");
    cli.option("--max-time", r.max_time, "longest flow time when --t-end is 0 (s)");
    cli.option("--csv-every", r.csv_every, "front.csv interval (s)");
    cli.option("--vtk-every", r.vtk_every, "particle output interval (s); 0: none");
    cli.option("--out", r.out, "output folder");
    if (!cli.parse(argc, argv)) return 0;
    lbdem::require(r.dim == 2 || r.dim == 3, "--dim = ", r.dim, " must be 2 or 3");
    lbdem::require(seed >= 0, "--seed = ", seed, " must be >= 0");
    lbdem::require(r.csv_every > 0, "--csv-every = ", r.csv_every, " must be > 0");
    lbdem::require(r.t_end >= 0 && r.vtk_every >= 0, "--t-end and --vtk-every must be >= 0");
    lbdem::require(r.window > 0 && r.still > 0 && r.max_time > 0,
                   "--window, --still and --max-time must be > 0");
    c.seed = unsigned(seed);
    c.validate();
    using rolling =
        dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory, dem::SDSRolling>;
    if (c.rolling_friction > 0)
      return r.dim == 2 ? simulate<2, rolling>(c, r) : simulate<3, rolling>(c, r);
    return r.dim == 2 ? simulate<2, dem::PaperLaw>(c, r) : simulate<3, dem::PaperLaw>(c, r);
  });
}
