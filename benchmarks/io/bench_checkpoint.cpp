// Cost of a checkpoint (io/checkpoint.hpp through the objects' save/load): bytes, write and read
// time of a D3Q19 fluid of n³ cells and of a DEM system of N spheres in contact, scaled per
// million cells and per 10⁴ particles, each with a peer measured in the same run: one fluid step
// (the streaming sweep, bandwidth-bound like the write) and one DEM step. Median of --repeat.
// The files go to the page cache: the times are the copy, checksum and write() calls, not the
// disk's speed.
//
//   build/gcc/benchmarks/io/checkpoint_bench --n 100 --particles 10000 --repeat 5 --dir /tmp/ckp
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "lbdem/dem.hpp"
#include "lbdem/io/cli.hpp"
#include "lbdem/lbm.hpp"

namespace {
using namespace lbdem;
using Clock = std::chrono::steady_clock;

template <class F>
double median_seconds(int repeat, F&& f) {
  std::vector<double> t;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

struct Cost {
  double bytes, write, read, peer;
};

template <class Obj>
Cost checkpoint_cost(const Obj& obj, Obj& into, const std::filesystem::path& path, int repeat,
                     double peer) {
  const double write = median_seconds(repeat, [&] {
    io::CheckpointWriter w(path, "bench", 1);
    obj.save(w, "x");
    w.commit();
  });
  const double read = median_seconds(repeat, [&] {
    const io::CheckpointReader r(path, "bench");
    into.load(r, "x");
  });
  return {double(std::filesystem::file_size(path)), write, read, peer};
}

}  // namespace

int main(int argc, char** argv) {
  return io::run_main([&] {
    int n = 100, particles = 10000, repeat = 5;
    std::string dir = "/tmp/lbdem_checkpoint_bench";
    io::CommandLine cli("checkpoint_bench",
                        "Bytes and seconds of a fluid's and a DEM system's "
                        "checkpoint, against a step of each");
    cli.option("--n", n, "fluid cells per side (D3Q19, periodic)");
    cli.option("--particles", particles, "spheres (a cubic packing in contact)");
    cli.option("--repeat", repeat, "runs of each measurement (the median is printed)");
    cli.option("--dir", dir, "output folder");
    if (!cli.parse(argc, argv)) return 0;
    require(n >= 4 && particles >= 8 && repeat >= 1, "--n >= 4, --particles >= 8, --repeat >= 1");
    std::filesystem::create_directories(dir);

    using L = lattice::D3Q19;
    using F = lbm::Fluid<L, double, lbm::BGK<L, double>>;
    lbm::Domain<3> d;
    d.size = {n, n, n};
    F fluid(d, lbm::BGK<L, double>(0.8)), other(d, lbm::BGK<L, double>(0.8));
    fluid.step();
    const double step = median_seconds(repeat, [&] { fluid.step(); });
    const Cost fc =
        checkpoint_cost(fluid, other, std::filesystem::path(dir) / "fluid.ckp", repeat, step);
    const double cells = double(n) * n * n;

    using M = dem::Model<double, 3, dem::PaperLaw>;
    const int side = int(std::ceil(std::cbrt(double(particles))));
    const double r = 1e-3, a = 2 * r * 0.999;  // a slight overlap: every neighbour in contact
    dem::Domain<double, 3> box;
    box.lo = Vec<double, 3>::Zero(), box.hi = Vec<double, 3>::Constant(side * a);
    box.periodic = {true, true, true};
    const auto make = [&] {
      dem::System<M> s(box);
      dem::Material<double> m;
      m.density = 2500, m.stiffness = 1e4;
      const int id = s.add_material(m);
      for (int k = 0; k < particles; ++k) {
        const int i = k % side, j = (k / side) % side, l = k / (side * side);
        s.add_particle(Vec<double, 3>((i + 0.5) * a, (j + 0.5) * a, (l + 0.5) * a),
                       Vec<double, 3>::Zero(), r, id);
      }
      s.settings.start_overlap = 1e-2;
      s.settings.warn_small_step = false;
      return s;
    };
    dem::System<M> sys = make(), sys2 = make();
    sys.initialize();
    const double dt = sys.step_limits().contact_time / 20;
    sys.step(dt);
    const double dem_step = median_seconds(repeat, [&] { sys.step(dt); });
    const Cost pc =
        checkpoint_cost(sys, sys2, std::filesystem::path(dir) / "dem.ckp", repeat, dem_step);
    const double pn = double(sys.particles.size());

    std::printf(
        "| state | size | bytes | write | read | peer: one step |\n|---|---|---|---|---|---|\n");
    std::printf(
        "| fluid D3Q19 double, per 10^6 cells | %d^3 | %.1f MB | %.3f s (%.1f steps) | "
        "%.3f s (%.1f steps) | %.4f s |\n",
        n, fc.bytes / cells, fc.write / cells * 1e6, fc.write / fc.peer, fc.read / cells * 1e6,
        fc.read / fc.peer, fc.peer / cells * 1e6);
    std::printf(
        "| DEM double, per 10^4 particles | %.0f, %ld contacts | %.2f MB | %.4f s (%.1f "
        "steps) | %.4f s (%.1f steps) | %.5f s |\n",
        pn, long(sys.contact_count()), pc.bytes / pn * 1e4 / 1e6, pc.write / pn * 1e4,
        pc.write / pc.peer, pc.read / pn * 1e4, pc.read / pc.peer, pc.peer / pn * 1e4);
    return 0;
  });
}
