// Energy of the elastic frictionless gas (scenes/elastic_gas.hpp) under plain velocity Verlet and
// the two shadow-energy corrections (dem/integrator.hpp). Writes energy.csv: the running maximum
// of |E − E0|/E0 at contact-free instants against collisions per particle, one column per
// integrator, and summary.json; plot with scripts/dem/plot_gas_energy.py.
//
//   elastic_gas --steps-per-tc 50 --collisions 1000 --out out/gas50
//   elastic_gas --dim 3 --law hertz --collisions 300 --out out/gas3h
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "lbdem/dem.hpp"
#include "lbdem/io/cli.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/scenes/elastic_gas.hpp"

namespace dem = lbdem::dem;
namespace io = lbdem::io;

namespace {
struct Options {
  int dim = 2;
  std::string law = "hooke";
  double steps_per_tc = 50;
  double collisions = 1000;
  int samples = 200;
  std::string out = "elastic_gas_out";
};

// Running maximum of the error sampled at `samples` equal steps of collisions per particle.
template <class Integrator, int D, class Normal>
std::vector<double> history(const Options& o, double& final_max) {
  std::vector<double> h(std::size_t(o.samples), 0.0);
  double run_max = 0;
  std::size_t next = 0;
  final_max = dem::elastic_gas_energy<Integrator, D, Normal>(
      o.steps_per_tc, o.collisions, [&](double done, double e) {
        run_max = std::max(run_max, e);
        while (next < h.size() && done >= o.collisions * double(next + 1) / o.samples)
          h[next++] = run_max;
      });
  for (; next < h.size(); ++next) h[next] = run_max;
  return h;
}

template <int D, class Normal>
int run(const Options& o) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double m_plain = 0, m_onset = nan, m_every = 0;
  const auto plain = history<dem::VelocityVerlet, D, Normal>(o, m_plain);
  std::vector<double> onset(std::size_t(o.samples), nan);
  if constexpr (Normal::exponent == 1)
    onset = history<dem::ShadowOnsetVerlet, D, Normal>(o, m_onset);
  const auto every = history<dem::ShadowCorrectedVerlet, D, Normal>(o, m_every);
  std::filesystem::create_directories(o.out);
  io::CsvWriter w(std::filesystem::path(o.out) / "energy.csv",
                  {"collisions_per_particle", "velocity_verlet", "shadow_onset_verlet",
                   "shadow_corrected_verlet"});
  for (std::size_t k = 0; k < plain.size(); ++k)
    w.row({o.collisions * double(k + 1) / o.samples, plain[k], onset[k], every[k]});
  io::Json j = io::Json::object();
  j["dim"] = D, j["law"] = o.law, j["steps_per_tc"] = o.steps_per_tc;
  j["collisions_per_particle"] = o.collisions;
  j["max_error_velocity_verlet"] = m_plain, j["max_error_shadow_corrected_verlet"] = m_every;
  if (Normal::exponent == 1) j["max_error_shadow_onset_verlet"] = m_onset;
  io::write_json(std::filesystem::path(o.out) / "summary.json", j);
  std::cout << "max |dE|/E over " << o.collisions << " collisions/particle at t_c/"
            << o.steps_per_tc << ": velocity_verlet " << m_plain << ", shadow_onset_verlet "
            << m_onset << ", shadow_corrected_verlet " << m_every << "\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  return io::run_main([&] {
    Options o;
    io::CommandLine cli("elastic_gas",
                        "energy of an elastic frictionless gas: plain vs shadow-corrected Verlet");
    cli.option("--dim", o.dim, "dimension: 2 (32 disks) or 3 (64 spheres)");
    cli.choice("--law", o.law, {"hooke", "hertz"}, "normal contact law");
    cli.option("--steps-per-tc", o.steps_per_tc, "time steps per contact time, dt = t_c / this");
    cli.option("--collisions", o.collisions, "collisions per particle to run");
    cli.option("--samples", o.samples, "rows of energy.csv");
    cli.option("--out", o.out, "output folder");
    if (!cli.parse(argc, argv)) return 0;
    lbdem::require(o.dim == 2 || o.dim == 3, "--dim = ", o.dim, " must be 2 or 3");
    lbdem::require(o.samples > 0, "--samples = ", o.samples, " must be > 0");
    if (o.dim == 2) return o.law == "hooke" ? run<2, dem::Hooke>(o) : run<2, dem::Hertz>(o);
    return o.law == "hooke" ? run<3, dem::Hooke>(o) : run<3, dem::Hertz>(o);
  });
}
