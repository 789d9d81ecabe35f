// Submerged granular column collapse (Ge et al., arXiv 2408.13730; docs/design.md §8): the
// project's main job. A column of glass beads is deposited behind a gate, the tank is filled with
// liquid at rest, the gate is removed and the column collapses through it. LBM (D2Q9 disks or a
// D3Q19 slab, periodic across its width or, with --side-walls, between walls as in the paper's
// tank; --rough-base puts it on a layer of fixed grains) coupled to DEM by the scheme --scheme
// names (scheme_*.cpp, one translation unit each; run.hpp holds the run).
//
// Writes to --out:
//   front.csv      t, front, height of the connected deposit
//   summary.json   every input, the derived lattice parameters, L_f, H_f, run-out, final φ, cost;
//                  whether the run completed (a stopped run reports its last recorded state)
//   limiter.csv    with --scheme paper: cells limited per step, momentum the limiter removed
//   particles.pvd + particles_NNNN.vtp, fluid.pvd + fluid_NNNN.vti (physical units)
//   snapshots/     with --snapshot-every: series.csv + particles_/contacts_NNNN.csv for
//                  lbdem-cg --series
//   cg/            with --cg-every: the paper's RVE fields and probes in time (docs/guide-cg.md)
//   checkpoint.ckp with --checkpoint-every: the whole state, for --restart (docs/guide-io.md)
//   failure.ckp    when the run stops on an instability: the state it stopped in
//
// Defaults: a small column (L_i = 3 cm, A = 1.33) in a 2D 15 cm tank at 7 cells per mean diameter,
// in the paper's most viscous fluid (η_f = 0.5 g/(cm s)), 0.5 s of flow, with the paper's coupling
// (--scheme paper: at the collapse's τ ≈ 0.56 its drag is the closest of the PSM schemes,
// docs/validation-coupling.md). The paper's column is
//   collapse --length 0.09 --tank-length 0.38 --t-end 3
// and a thin 3D slab is --dim 3 (cost: ~ (slab width / Δx) × the 2D run, with D3Q19).
#include "../common/column_options.hpp"
#include "lbdem/io/cli.hpp"
#include "run.hpp"

namespace dem = lbdem::dem;
namespace io = lbdem::io;
using lbdem::examples::collapse::Run;

int main(int argc, char** argv) {
  return io::run_main([&] {
    dem::ColumnCollapse<double> c;
    c.column_length = 0.03;
    c.tank_length = 0.15;
    Run r;
    int seed = 1;
    io::CommandLine cli("collapse",
                        "Submerged granular column collapse (LBM-DEM, partially saturated "
                        "coupling): 2D disks or a 3D slab, periodic across its width or between "
                        "side walls");
    cli.option("--dim", r.dim, "2 (disks, D2Q9) or 3 (spheres in a slab, D3Q19)");
    cli.option("--cells-per-diameter", r.cells_per_diameter, "lattice resolution d / dx");
    cli.option("--tau", r.tau, "LBM relaxation time; 0: set by --u-lattice");
    cli.option("--u-lattice", r.u_lattice,
               "lattice speed of sqrt(g H_i), sets dt (and tau with the viscosity)");
    cli.option("--viscosity", r.viscosity,
               "fluid dynamic viscosity (Pa s); water 1e-3 needs tau -> 1/2: add --smagorinsky");
    cli.option("--fluid-density", r.fluid_density, "fluid density (kg/m^3)");
    cli.choice("--collision", r.collision, {"bgk", "trt"}, "fluid collision operator");
    cli.option("--smagorinsky", r.smagorinsky, "Smagorinsky constant (0: no eddy viscosity)");
    cli.option("--hydro-radius", r.hydro_radius,
               "radius the fluid sees / contact radius; 0: 0.8 in 2D (touching disks would seal "
               "the pores), 1 in 3D");
    cli.choice("--scheme", r.scheme, {"psm", "psm-tau", "edge", "paper", "bb"},
               "psm: plane-cut coverage, B = eps, Noble-Torczynski; psm-tau: the same with "
               "B(eps, tau); edge: the paper's edge-length coverage and B(eps, tau), one particle "
               "per cell, Noble-Torczynski; paper: the paper's (MechSys's) whole configuration, "
               "solver::PaperModel (its LES constant Sc from --smagorinsky, 0: 0.17); bb: "
               "momentum-exchange bounce-back (Wen et al. 2014)");
    lbdem::examples::add_column_options(cli, c);
    cli.option("--seed", seed, "random seed of the fill");
    cli.option("--t-end", r.t_end, "flow time to simulate after the gate opens (s)");
    cli.option("--csv-every", r.csv_every, "front.csv interval (s)");
    cli.option("--vtk-every", r.vtk_every, "VTK output interval (s); 0: none");
    cli.option("--snapshot-every", r.snapshot_every,
               "particle/contact CSV snapshots for lbdem-cg (s); 0: none");
    cli.option("--cg-every", r.cg_every,
               "coarse-grain the grains in the run every this many s into OUT/cg (the paper's "
               "RVE grid and probes; 0.01: its 100 fps; 0: none)");
    std::string probes;
    cli.option("--probes", probes,
               "probes NAME:x,z;NAME:x,z... (x in L_i, z in H_i; empty: C1-C7, docs/guide-cg.md)");
    cli.option("--checkpoint-every", r.checkpoint_every,
               "write the whole state to OUT/checkpoint.ckp every this many s of flow (atomic: "
               "a run killed while writing keeps the previous one); 0: never");
    cli.option("--checkpoint-wall", r.checkpoint_wall,
               "also write it every this many s of wall time (for a run that a queue may kill); "
               "0: never");
    cli.option("--restart", r.restart,
               "continue the run a checkpoint holds (the same physics flags; output and cadence "
               "flags and --t-end may differ); empty: a fresh run");
    cli.option("--out", r.out, "output folder");
    if (!cli.parse(argc, argv)) return 0;
    for (std::size_t b = 0; b < probes.size();) {
      const std::size_t e = std::min(probes.find(';', b), probes.size());
      if (e > b) r.probes.push_back(probes.substr(b, e - b));
      b = e + 1;
    }
    r.inputs = cli.to_json();
    r.physics = lbdem::examples::collapse::physics_flags(r.inputs);
    lbdem::require(r.dim == 2 || r.dim == 3, "--dim = ", r.dim, " must be 2 or 3");
    lbdem::require(r.cells_per_diameter >= 2, "--cells-per-diameter = ", r.cells_per_diameter,
                   " must be >= 2");
    lbdem::require(r.viscosity > 0 && r.fluid_density > 0,
                   "--viscosity and --fluid-density must be > 0");
    lbdem::require(r.t_end > 0 && r.csv_every > 0 && r.vtk_every >= 0 && r.snapshot_every >= 0 &&
                       r.cg_every >= 0 && r.checkpoint_every >= 0 && r.checkpoint_wall >= 0,
                   "--t-end and --csv-every must be > 0, --vtk-every, --snapshot-every, "
                   "--cg-every, --checkpoint-every and --checkpoint-wall >= 0");
    lbdem::require(seed >= 0, "--seed = ", seed, " must be >= 0");
    c.seed = unsigned(seed);
    c.validate();
    namespace cl = lbdem::examples::collapse;
    if (r.scheme == "paper") return cl::run_paper(c, r);
    if (r.scheme == "psm-tau") return cl::run_psm_tau(c, r);
    if (r.scheme == "edge") return cl::run_edge(c, r);
    if (r.scheme == "bb") return cl::run_bb(c, r);
    return cl::run_psm(c, r);
  });
}
