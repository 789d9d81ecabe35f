// DEM throughput on the settling bed of benchmarks/peers/liggghts_settle_hooke.in:
// spheres d = 1 mm, ρ = 2500 kg/m³, released from a jittered simple-cubic lattice of spacing
// 1.01 d (nx × ny × nz), periodic in x and y, a floor wall, Hooke + tangential history (Coulomb),
// e = 0.5, μ = 0.5, Δt = 2e-6 s, gravity. k_n is LIGGGHTS' `hooke` stiffness for its inputs
// (Y = 5e6 Pa, ν = 0.45, characteristic velocity 1 m/s):
//   k_n = 16/15 √R* Y* (15 m* V² / (16 √R* Y*))^{1/5},  Y* = Y / (2 (1 − ν²)),  R* = d/4, m* = m/2.
// Counters: particle-steps/s, contacts/s (contacts per step × steps / s), neighbour-search share.
// Args: nx, ny, nz, threads. As in the LIGGGHTS input: 500 warm-up steps, then 2000 timed.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "lbdem/dem.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace dem = lbdem::dem;
using V3 = lbdem::Vec<double, 3>;
using Sys = dem::System<dem::Model<double, 3, dem::PaperLaw>>;

namespace {
double liggghts_hooke_kn(double d, double rho) {
  const double Y = 5e6, nu = 0.45, v = 1.0;
  const double ystar = Y / (2 * (1 - nu * nu)), rstar = d / 4;
  const double mstar = rho * std::numbers::pi * d * d * d / 6 / 2;
  return 16.0 / 15 * std::sqrt(rstar) * ystar *
         std::pow(15 * mstar * v * v / (16 * std::sqrt(rstar) * ystar), 0.2);
}

std::unique_ptr<Sys> make_bed(int nx, int ny, int nz) {
  const double d = 1e-3, a = 1.01e-3;
  dem::Domain<double, 3> dom;
  dom.lo = V3::Zero(), dom.hi = V3(nx * a, ny * a, 2.1 * nz * a);
  dom.periodic = {true, true, false};
  auto s = std::make_unique<Sys>(dom);
  dem::Material<double> m;
  m.density = 2500, m.stiffness = liggghts_hooke_kn(d, 2500), m.restitution = 0.5, m.friction = 0.5;
  m.tangential_damping_ratio = 1.0;  // LIGGGHTS hooke/history: γ_t = γ_n
  const int id = s->add_material(m);
  dem::Wall<double, 3> floor;
  floor.normal = V3::UnitZ(), floor.material = id;
  s->add_wall(floor);
  std::mt19937 rng(15485863);
  std::uniform_real_distribution<double> u(-5e-6, 5e-6);
  s->particles.reserve(nx * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const V3 x((i + 0.5) * a + u(rng), (j + 0.5) * a + u(rng), (k + 0.5) * a + 0.5e-5 + u(rng));
        s->add_particle(x, V3::Zero(), d / 2, id);
      }
  s->gravity = V3(0, 0, -9.81);
  s->settings.skin = 1e-4;  // the LIGGGHTS input's `neighbor 0.0001 bin`
  s->settings.check_interval = 1000;
  s->settings.warn_small_step = false;
  return s;
}

void BM_SettlingBed(benchmark::State& state) {
  const int nx = int(state.range(0)), ny = int(state.range(1)), nz = int(state.range(2));
  const int threads = int(state.range(3));
#if defined(_OPENMP)
  omp_set_num_threads(threads);
#else
  if (threads > 1) state.SkipWithError("built without OpenMP");
#endif
  auto s = make_bed(nx, ny, nz);
  const double dt = 2e-6;
  s->run(dt, 500);  // warm-up, as the LIGGGHTS input's nwarm = 500
  // timed: 2000 steps (the input's nsteps), in blocks of 100 with the contact count sampled
  // between blocks (outside the timing)
  const int blocks = 20, steps = 100;
  double contacts = 0, elapsed = 0, nb = 0;
  for (auto _ : state) {
    const double nb0 = s->neighbor_seconds();
    for (int b = 0; b < blocks; ++b) {
      const auto t0 = std::chrono::steady_clock::now();
      s->run(dt, steps);
      elapsed += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      state.PauseTiming();
      contacts += double(s->contact_count()) * steps;
      state.ResumeTiming();
    }
    nb += s->neighbor_seconds() - nb0;
  }
  const double n = double(s->particles.size());
  const double total_steps = double(blocks) * steps * double(state.iterations());
  state.counters["particles"] = n;
  state.counters["threads"] = threads;
  state.counters["particle_steps_per_s"] = n * total_steps / elapsed;
  state.counters["contacts_per_s"] = contacts / elapsed;
  state.counters["contacts_per_particle"] = contacts / total_steps / n;
  state.counters["neighbor_share"] = nb / elapsed;
  state.counters["list_builds"] = double(s->neighbors().builds());
}
}  // namespace

// (a) the LIGGGHTS bed: 30 × 20 × 40 = 24,000 spheres; (b) 50 × 50 × 40 = 100,000 spheres.
BENCHMARK(BM_SettlingBed)
    ->Args({30, 20, 40, 1})
    ->Args({30, 20, 40, 2})
    ->Args({50, 50, 40, 1})
    ->Args({50, 50, 40, 2})
    ->ArgNames({"nx", "ny", "nz", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

BENCHMARK_MAIN();
