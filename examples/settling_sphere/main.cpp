// settling_sphere: a sphere released from rest in a closed box of liquid, after ten Cate,
// Nieuwstad, Derksen & Van den Akker 2002 (Phys. Fluids 14:4012; tests/data/tencate_cases.csv):
// d = 15 mm, rho_s = 1120 kg/m^3, box 100 x 100 x 160 mm, released with its bottom 120 mm above
// the floor. Coupled LBM-DEM through solver::Solver (PSM or bounce-back, buoyancy mode). Writes
// <out>/settling_sphere.csv (t, centre height, gap to the floor or ceiling, velocity along the
// buoyant weight, Re) and <out>/summary.json (inputs, maximum velocity, steps, wall time, MLUPS,
// whether the run stayed stable). A light sphere (--rho-s below the fluid's) rises: release it
// low (--release-bottom). --added-mass C_m turns on virtual mass (solver::Settings).
//
// --geometry periodic: the sphere in a periodic cube instead (solver/periodic_settling.hpp, the
// moving form of the Zick & Homsy 1982 array, lattice units): steady drag coefficient K for any
// density ratio; the density-ratio scan (scripts/coupling/density_ratio_scan.py) runs this.
//
//   settling_sphere --case E1 --cells-per-diameter 8           (NT PSM, B = eps: the default)
//   settling_sphere --case E2 --scheme paper                    (solver::PaperModel)
//   settling_sphere --case E2 --scheme nt --weighting tau --collision trt --dem-substeps 10
//   settling_sphere --geometry periodic --rho-s 485 --rho-f 970 --scheme nt --added-mass 0.5
#include "lbdem/io/cli.hpp"
#include "settling.hpp"

using namespace lbdem;
using namespace lbdem::examples::settling_sphere;

int main(int argc, char** argv) {
  return io::run_main([&] {
    Options o;
    io::CommandLine cli("settling_sphere",
                        "A sphere settling in a closed box (ten Cate et al. 2002, cases E1-E4), "
                        "coupled LBM-DEM with the PSM");
    cli.choice("--case", o.case_name, {"E1", "E2", "E3", "E4"}, "ten Cate et al. fluid (Table 1)");
    cli.option("--rho-f", o.rho_f, "fluid density kg/m^3 (0: from the case)");
    cli.option("--mu-f", o.mu_f, "fluid dynamic viscosity Pa s (0: from the case)");
    cli.option("--rho-s", o.rho_s, "sphere density kg/m^3");
    cli.option("--diameter", o.diameter, "sphere diameter m");
    cli.option("--release-bottom", o.release_bottom, "height of the sphere's bottom at release m");
    cli.option("--box-x", o.box_x, "box width m");
    cli.option("--box-y", o.box_y, "box depth m");
    cli.option("--box-z", o.box_z, "box height m");
    cli.option("--gravity", o.gravity, "gravitational acceleration m/s^2");
    cli.option("--cells-per-diameter", o.cells_per_diameter, "resolution d/dx");
    cli.option("--u-lattice", o.u_lattice, "lattice speed of u_inf; sets dt (unless --tau)");
    cli.option("--tau", o.tau, "relaxation time (0: from --u-lattice)");
    cli.option("--end-time", o.end_time, "simulated time s (0: 1.5 release height / u_inf)");
    cli.option("--stiffness", o.stiffness, "Hooke contact stiffness N/m (sphere-wall)");
    cli.option("--restitution", o.restitution, "normal restitution coefficient");
    cli.option("--dem-substeps", o.dem_substeps, "DEM sub-steps per LBM step (0: t_c/20)");
    cli.option("--output-every", o.output_every, "steps between CSV rows");
    cli.choice("--scheme", o.scheme, {"paper", "nt", "superposition", "bb", "bb-ladd"},
               "nt (default) = PlaneCut + Noble-Torczynski, superposition = PlaneCut + Holdych's "
               "operator, both with --weighting (default B = eps); paper = the paper's whole "
               "configuration (solver::PaperModel: EdgeLength + WeightTau + SolidMechSys, the "
               "population limiter, MechSys's LES, u_s of the previous step, one DEM step per "
               "fluid step); bb = momentum-exchange bounce-back with refill, Wen et al. 2014 "
               "force; bb-ladd = the same with Ladd's force");
    cli.choice("--weighting", o.weighting, {"tau", "linear"},
               "PSM weighting for --scheme nt|superposition");
    cli.option("--added-mass", o.added_mass,
               "virtual mass coefficient C_m (0: off; 0.5 for a sphere), Schwarz et al. 2015");
    cli.option("--min-density-ratio", o.min_density_ratio,
               "override the solver's density-ratio guard (< 0: its default limits)");
    cli.option("--allow-unstable-coupling", o.allow_unstable_coupling,
               "run a regime the coupling scheme refuses (bounce-back with moving particles at "
               "tau < 0.6 or TRT; the MechSys operator with the current solid velocity)");
    cli.option("--initial-velocity", o.initial_velocity,
               "release speed along the buoyant weight m/s (box geometry)");
    cli.choice("--geometry", o.geometry, {"box", "periodic"},
               "box = ten Cate's closed box; periodic = sphere in a periodic cube (Zick & Homsy "
               "array, lattice units, uses --rho-s/--rho-f, --cells-per-diameter, --tau (0: 1))");
    cli.option("--period-cells", o.period_cells, "periodic: cube side in cells");
    cli.option("--steps", o.steps, "periodic: LBM steps");
    cli.option("--target-speed", o.target_speed,
               "periodic: expected relative superficial velocity (lattice), sets the weight");
    cli.choice("--collision", o.collision, {"bgk", "trt", "mrt"}, "fluid collision operator");
    cli.choice("--real", o.real, {"double", "float"}, "floating-point type");
    cli.option("--out", o.out, "output folder");
    if (!cli.parse(argc, argv)) return 0;
    for (auto [name, v] : {std::pair{"--rho-s", o.rho_s},
                           {"--diameter", o.diameter},
                           {"--box-x", o.box_x},
                           {"--box-y", o.box_y},
                           {"--box-z", o.box_z},
                           {"--cells-per-diameter", o.cells_per_diameter},
                           {"--u-lattice", o.u_lattice},
                           {"--stiffness", o.stiffness}})
      require(v > 0 && std::isfinite(v), name, " = ", v, " must be finite and > 0");
    require(o.rho_f >= 0 && o.mu_f >= 0 && o.tau >= 0 && o.end_time >= 0,
            "--rho-f, --mu-f, --tau and --end-time must be >= 0 (0 = default)");
    require(o.tau == 0 || o.tau > 0.5, "--tau = ", o.tau, " must be > 0.5 (or 0)");
    require(o.restitution > 0 && o.restitution <= 1, "--restitution = ", o.restitution,
            " must lie in (0, 1]");
    require(o.release_bottom > 0 && o.release_bottom + o.diameter < o.box_z,
            "--release-bottom = ", o.release_bottom, " must leave the sphere inside the box (0, ",
            o.box_z - o.diameter, ")");
    require(o.dem_substeps >= 0 && o.output_every > 0,
            "--dem-substeps must be >= 0 and --output-every > 0");
    require(std::isfinite(o.added_mass) && o.added_mass >= 0, "--added-mass = ", o.added_mass,
            " must be finite and >= 0");
    require(o.initial_velocity >= 0, "--initial-velocity = ", o.initial_velocity, " must be >= 0");
    require(o.period_cells >= 4 && o.steps >= 2, "--period-cells must be >= 4 and --steps >= 2");
    io::Json s = io::Json::object();
    s["case"] = o.case_name;
    s["rho_s"] = o.rho_s;
    s["diameter_m"] = o.diameter;
    s["cells_per_diameter"] = o.cells_per_diameter;
    s["scheme"] = o.scheme;
    s["weighting"] = o.scheme == "paper"                                 ? std::string("tau")
                     : (o.scheme == "nt" || o.scheme == "superposition") ? o.weighting
                                                                         : std::string("none");
    s["collision"] = o.collision;
    s["real"] = o.real;
    s["gravity_mode"] = "buoyancy";
    s["geometry"] = o.geometry;
    s["added_mass_coefficient"] = o.added_mass;
    s["min_density_ratio_override"] = o.min_density_ratio;
    s["initial_velocity_m_s"] = o.initial_velocity;
    s["reference"] = "ten Cate et al. 2002, Phys. Fluids 14:4012, Table 1";
    if (o.scheme == "paper") return run_paper(o, s);
    if (o.scheme == "superposition") return run_superposition(o, s);
    if (o.scheme == "bb" || o.scheme == "bb-ladd") return run_bb(o, s);
    return run_nt(o, s);
  });
}
