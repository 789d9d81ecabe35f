// lbdem-cg: applies the coarse-graining module to a snapshot series of particles and contacts and
// writes the CG fields per RVE and time (CSV, optionally .vti), their time average with standard
// errors, and the G-rheology fits. See docs/guide-cg.md.
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "lbdem/core/error.hpp"
#include "options.hpp"

namespace lbdem_cg {

namespace {
const char* usage = R"(lbdem-cg: coarse-grain particle/contact snapshots into continuum rheology

input (one of):
  --series FILE        series index CSV: t,particles[,contacts] (paths relative to it)
  --particles FILE     one particles CSV (with --contacts FILE)
  --contacts FILE      contacts CSV for --particles
grid and kernel:
  --dim N              2 (disks) or 3 (spheres)                          [3]
  --coords C           resolved axes: xyz, xy, xz, z, x, bulk (3D); xy, x, y, bulk (2D) [xz]
  --kernel K           box (exact volume), box-centre, lucy, gauss       [box]
  --cell H             RVE / grid cell size                              [0.9]
  --stencil S          box: RVE = (2S+1) cells per resolved axis         [0]
  --width W            lucy: cut-off radius; gauss: standard deviation   [= cell]
  --cutoff C           gauss: cut-off in widths                          [3]
  --line-points N      smooth kernels: points per contact line           [4]
  --lo X,Y[,Z]         domain corner (default: particle bounding box)
  --hi X,Y[,Z]         domain corner
  --periodic AXES      periodic axes, e.g. y or xy
rheology:
  --eta-f V            fluid viscosity (0: dry)                          [0]
  --rho-s V            grain density (0: from the data)                  [0]
  --d V                grain diameter (0: RVE mean)                      [0]
  --GY V               yield G_Y (default: estimated where phi leaves phi0)
  --G0 V               fluid-like threshold G_0                          [0.002]
  --phi0 V             initial phi for the G_Y estimate (default: first snapshot mean)
  --phi-tol V          departure from phi0 that marks yielding           [0.005]
  --raw-temperature    fluctuations about the RVE mean only (no mean-shear removal)
averaging and output:
  --t-start T          averaging window start                            [first]
  --t-end T            averaging window end                              [last]
  --out DIR            output folder                                     [out/cg]
  --vti                also write one .vti per snapshot
  --help               this text
)";
}  // namespace

std::vector<double> parse_list(const std::string& flag, const std::string& s, int n) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    bool ok = true;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      ok = false;
    }
    lbdem::require(ok && used == item.size(), "lbdem-cg: ", flag, " '", s,
                   "' must be a comma-separated list of ", n, " numbers");
    v.push_back(x);
  }
  lbdem::require(static_cast<int>(v.size()) == n, "lbdem-cg: ", flag, " '", s, "' has ", v.size(),
                 " numbers, need ", n, " (one per dimension)");
  return v;
}

bool parse(int argc, char** argv, Options& o) {
  std::map<std::string, std::string*> strings{{"--series", &o.series},
                                              {"--particles", &o.particles},
                                              {"--contacts", &o.contacts},
                                              {"--out", &o.out},
                                              {"--coords", &o.coords},
                                              {"--kernel", &o.kernel},
                                              {"--periodic", &o.periodic},
                                              {"--lo", &o.lo},
                                              {"--hi", &o.hi}};
  std::map<std::string, double*> reals{
      {"--cell", &o.cell},       {"--width", &o.width},     {"--cutoff", &o.cutoff},
      {"--eta-f", &o.eta_f},     {"--rho-s", &o.rho_s},     {"--d", &o.d},
      {"--GY", &o.G_Y},          {"--G0", &o.G_0},          {"--phi0", &o.phi0},
      {"--phi-tol", &o.phi_tol}, {"--t-start", &o.t_start}, {"--t-end", &o.t_end}};
  std::map<std::string, int*> ints{
      {"--dim", &o.dim}, {"--stencil", &o.stencil}, {"--line-points", &o.line_points}};
  std::map<std::string, bool*> flags{{"--vti", &o.vti}, {"--raw-temperature", &o.raw_temperature}};
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--help" || a == "-h") {
      std::fputs(usage, stdout);
      return false;
    }
    if (auto f = flags.find(a); f != flags.end()) {
      *f->second = true;
      continue;
    }
    const bool known = strings.count(a) || reals.count(a) || ints.count(a);
    lbdem::require(known, "lbdem-cg: unknown flag '", a, "' (see --help)");
    lbdem::require(k + 1 < argc, "lbdem-cg: ", a, " needs a value");
    const std::string v = argv[++k];
    if (auto s = strings.find(a); s != strings.end()) {
      *s->second = v;
      continue;
    }
    std::size_t used = 0;
    bool ok = true;
    double x = 0;
    try {
      x = std::stod(v, &used);
    } catch (const std::exception&) {
      ok = false;
    }
    lbdem::require(ok && used == v.size(), "lbdem-cg: ", a, " '", v, "' is not a number");
    if (auto r = reals.find(a); r != reals.end()) {
      *r->second = x;
    } else {
      lbdem::require(x == static_cast<int>(x), "lbdem-cg: ", a, " '", v, "' must be an integer");
      *ints[a] = static_cast<int>(x);
    }
  }
  lbdem::require(!o.series.empty() || !o.particles.empty(),
                 "lbdem-cg: give --series FILE or --particles FILE (see --help)");
  lbdem::require(o.series.empty() || o.particles.empty(),
                 "lbdem-cg: --series and --particles exclude each other");
  lbdem::require(o.dim == 2 || o.dim == 3, "lbdem-cg: --dim ", o.dim, " must be 2 or 3");
  return true;
}

}  // namespace lbdem_cg

int main(int argc, char** argv) {
  try {
    lbdem_cg::Options o;
    if (!lbdem_cg::parse(argc, argv, o)) return 0;
    return o.dim == 2 ? lbdem_cg::run2d(o) : lbdem_cg::run3d(o);
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 2;
  }
}
