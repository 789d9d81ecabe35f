// drag_array: Stokes drag on a fixed sphere in a periodic simple cubic array (Zick & Homsy 1982,
// J. Fluid Mech. 115:13), or on a random array of spheres (van der Hoef, Beetstra & Kuipers 2005,
// J. Fluid Mech. 528:233), with the PSM or bounce-back coupling; see docs/guide-coupling.md and
// docs/validation-coupling.md. Writes <out>/drag_array.csv (steps, U, K) and <out>/summary.json.
//
//   drag_array --phi 0.125 --cells-per-diameter 16 --scheme paper   (solver::PaperModel's fluid)
//   drag_array --phi 0.3 --cells 40 --scheme nt --weighting linear --collision trt
//   drag_array --packing random --phi 0.6 --spheres 54 --cells-per-diameter 8 --tau 0.556
#include <numbers>

#include "drag.hpp"
#include "lbdem/io/cli.hpp"

using namespace lbdem;
using namespace lbdem::examples::drag_array;

int main(int argc, char** argv) {
  return io::run_main([&] {
    Options o;
    io::CommandLine cli(
        "drag_array",
        "Stokes drag on a sphere in a periodic simple cubic array (PSM or bounce-back) against "
        "Zick & Homsy 1982; K = F/(6 pi mu a U), U the superficial velocity");
    cli.option("--phi", o.phi,
               "solid volume fraction, (0, pi/6 = 0.5236] (cubic close packing); random: < 0.64");
    cli.option("--cells-per-diameter", o.cells_per_diameter,
               "resolution 2a/dx (the period is rounded to whole cells)");
    cli.option("--cells", o.cells, "period L in cells (overrides --cells-per-diameter; 0 = off)");
    cli.option("--tau", o.tau, "relaxation time (> 0.5)");
    cli.option("--u", o.u, "target superficial velocity, lattice units (sets Re; Stokes: <= 1e-2)");
    cli.choice("--scheme", o.scheme, {"paper", "nt", "superposition", "mechsys", "bb", "bb-ladd"},
               "paper = the paper's configuration (solver::PaperModel: PaperPsm, BGK in MechSys's "
               "LES, the velocity-shift drive, the population limiter; --collision is ignored); "
               "nt, superposition, mechsys = that PSM solid operator (with --weighting and "
               "--coverage); bb / bb-ladd = momentum-exchange bounce-back (Wen / Ladd force)");
    cli.choice("--weighting", o.weighting, {"tau", "linear"},
               "B = eps(tau-1/2)/((1-eps)+(tau-1/2)) or B = eps");
    cli.choice("--coverage", o.coverage, {"planecut", "edge"}, "solid-fraction estimator");
    cli.choice("--collision", o.collision, {"bgk", "trt", "mrt"}, "fluid collision operator");
    cli.choice("--real", o.real, {"double", "float"}, "floating-point type");
    cli.choice("--packing", o.packing, {"cubic", "random"},
               "cubic = one sphere per period (Zick & Homsy 1982); random = --spheres equal "
               "spheres at random in the period (van der Hoef, Beetstra & Kuipers 2005), "
               "phi < 0.64, K per sphere and F = (1 - phi) K against their fit");
    cli.option("--spheres", o.spheres, "random packing: spheres in the period");
    cli.option("--seed", o.seed, "random packing: seed of the centres");
    cli.option("--max-steps", o.max_steps, "give up after this many steps");
    cli.option("--tolerance", o.tolerance, "steady when |dU|/U per 100 steps is below this");
    cli.option("--out", o.out, "output folder");
    if (!cli.parse(argc, argv)) return 0;
    require(o.phi > 0 && (o.packing == "random" || o.phi <= std::numbers::pi / 6),
            "--phi = ", o.phi, " must lie in (0, 0.5236] (simple cubic close packing pi/6)");
    require(o.cells_per_diameter >= 2, "--cells-per-diameter = ", o.cells_per_diameter,
            " must be >= 2");
    require(o.cells >= 0, "--cells = ", o.cells, " must be >= 0");
    require(o.tau > 0.5, "--tau = ", o.tau, " must be > 0.5");
    require(o.u > 0 && o.u < 0.1, "--u = ", o.u, " must lie in (0, 0.1)");
    require(o.max_steps > 0, "--max-steps = ", o.max_steps, " must be > 0");
    require(o.packing == "cubic" || (o.phi < 0.64 && o.spheres >= 2),
            "--packing random needs "
            "--phi < 0.64 (random close packing) and --spheres >= 2; got --phi ",
            o.phi, ", --spheres ", o.spheres);
    io::Json s = io::Json::object();
    s["case"] = "drag_array";
    s["phi"] = o.phi;
    s["tau"] = o.tau;
    s["u_target"] = o.u;
    s["scheme"] = o.scheme;
    const bool bb = o.scheme == "bb" || o.scheme == "bb-ladd";
    s["weighting"] = o.scheme == "paper" ? std::string("tau")
                     : bb                ? std::string("none")
                                         : o.weighting;
    s["coverage"] = o.scheme == "paper" ? std::string("edge")
                    : bb                ? std::string("solid nodes")
                                        : o.coverage;
    s["collision"] = o.scheme == "paper" ? std::string("bgk+smagorinsky-mechsys") : o.collision;
    s["real"] = o.real;
    if (o.scheme == "paper") return run_paper(o, s);
    if (bb) return run_bb(o, s);
    if (o.scheme == "nt") return run_nt(o, s);
    if (o.scheme == "superposition") return run_superposition(o, s);
    return run_mechsys(o, s);
  });
}
