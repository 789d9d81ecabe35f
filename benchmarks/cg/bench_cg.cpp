// Cost of one CG evaluation per particle and per contact, 1e4 .. 1e6 particles, 1 and 2 threads.
// Packing: spheres of d = 1 on a jittered cubic lattice (φ ≈ 0.5) with 3 contacts per particle
// (its +x, +y, +z neighbours). Each kernel runs twice, without and with the contacts, so that
// docs/performance-cg.md can separate the particle and contact costs.
// Args: {particles, threads, with_contacts}. Counters: ns_per_particle is the whole evaluation
// (binning, reduction, fields) divided by the particle count.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "lbdem/cg.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using namespace lbdem::cg;
using lbdem::index_t;

struct Packing {
  int n = 0;  // per axis
  double a = 1.0157;
  std::array<std::vector<double>, 3> x, v, c, f;
  std::vector<double> r, m;
  std::vector<index_t> ci, cj;
  explicit Packing(index_t particles) {
    n = static_cast<int>(std::lround(std::cbrt(static_cast<double>(particles))));
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> jit(-0.005, 0.005), vel(-1, 1);
    auto id = [&](int i, int j, int k) { return static_cast<index_t>(i + n * (j + n * k)); };
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double p[3] = {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a};
          for (int d = 0; d < 3; ++d) x[d].push_back(p[d] + jit(gen)), v[d].push_back(vel(gen));
          r.push_back(0.5);
          m.push_back(1.0);
        }
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int nb[3][3] = {{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}};
          for (const auto& q : nb) {
            if (q[0] >= n || q[1] >= n || q[2] >= n) continue;
            const index_t s = id(i, j, k), t = id(q[0], q[1], q[2]);
            ci.push_back(s);
            cj.push_back(t);
            for (int d = 0; d < 3; ++d) {
              c[d].push_back(0.5 * (x[d][s] + x[d][t]));
              f[d].push_back(x[d][s] - x[d][t]);  // repulsive, unit-ish magnitude
            }
          }
        }
  }
  [[nodiscard]] ParticleView<double, 3> particles() const {
    ParticleView<double, 3> p;
    p.n = static_cast<index_t>(r.size());
    for (int d = 0; d < 3; ++d) p.x.c[d] = {x[d].data(), 1}, p.v.c[d] = {v[d].data(), 1};
    p.radius = {r.data(), 1};
    p.mass = {m.data(), 1};
    return p;
  }
  [[nodiscard]] ContactView<double, 3> contacts(bool with) const {
    ContactView<double, 3> cv;
    if (!with) return cv;
    cv.n = static_cast<index_t>(ci.size());
    cv.i = {ci.data(), 1};
    cv.j = {cj.data(), 1};
    for (int d = 0; d < 3; ++d) cv.point.c[d] = {c[d].data(), 1}, cv.force.c[d] = {f[d].data(), 1};
    return cv;
  }
  [[nodiscard]] double side() const { return n * a; }
};

const Packing& packing(index_t n) {
  static std::vector<std::pair<index_t, Packing*>> cache;
  for (auto& [k, p] : cache)
    if (k == n) return *p;
  cache.emplace_back(n, new Packing(n));
  return *cache.back().second;
}

/// chunks: the scatter's partial sums (CoarseGrain::set_partial_sums), < 0 the default.
template <class Coords, class Kernel>
void run(benchmark::State& state, Kernel kernel, double cell, int chunks = -1) {
  const auto n = static_cast<index_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const bool with = state.range(2) != 0;
  const Packing& p = packing(n);
#if defined(_OPENMP)
  omp_set_num_threads(threads);
#endif
  const double L = p.side();
  CoarseGrain<double, 3, Coords, Kernel> cg({0, 0, 0}, {L, L, L}, cell, kernel);
  if (chunks >= 0) cg.set_partial_sums(chunks);
  const auto pv = p.particles();
  const auto cv = p.contacts(with);
  for (auto _ : state) {
    auto t = cg.compute(pv, cv);
    benchmark::DoNotOptimize(t.data.data());
  }
  const double np = static_cast<double>(pv.n), nc = static_cast<double>(cv.n);
  state.counters["particles"] = np;
  state.counters["contacts"] = nc;
  state.counters["rves"] = static_cast<double>(cg.grid().size());
  state.counters["chunks"] = static_cast<double>(cg.partial_sums());
  state.counters["ns_per_particle"] = benchmark::Counter(
      np * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["particles_per_s"] =
      benchmark::Counter(np, benchmark::Counter::kIsIterationInvariantRate);
}

// Box kernels up to 1e6 particles; the smooth kernels (a ~113-cell stencil per point and four
// points per contact line) up to 1e5, where their per-particle cost has already settled.
void sizes(benchmark::internal::Benchmark* b, long largest) {
  for (long n = 10000; n <= largest; n *= 10)
    for (long t : {1L, 2L})
      for (long c : {0L, 1L}) b->Args({n, t, c});
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.2);
}
void args(benchmark::internal::Benchmark* b) { sizes(b, 1000000); }
void small_args(benchmark::internal::Benchmark* b) { sizes(b, 100000); }

void BoxExact3d(benchmark::State& s) { run<XYZ>(s, Box{}, 3.0); }
void BoxCentre3d(benchmark::State& s) { run<XYZ>(s, Box{0, Box::Volume::centre}, 3.0); }
void BoxExactXZ(benchmark::State& s) { run<XZ>(s, Box{}, 3.0); }
void Lucy3d(benchmark::State& s) { run<XYZ>(s, Lucy(3.0), 1.0); }
void Gauss3d(benchmark::State& s) { run<XYZ>(s, Gauss(1.0, 3.0), 1.0); }
// The cost of the reproducible scatter: a fixed number of chunks (range 3; 0 = one per thread).
void LucyChunks3d(benchmark::State& s) {
  run<XYZ>(s, Lucy(3.0), 1.0, static_cast<int>(s.range(3)));
}
void chunk_args(benchmark::internal::Benchmark* b) {
  for (long t : {1L, 2L})
    for (long c : {0L, 2L, 4L, 8L}) b->Args({100000, t, 1, c});
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.2);
}

BENCHMARK(BoxExact3d)->Apply(args);
BENCHMARK(BoxCentre3d)->Apply(args);
BENCHMARK(BoxExactXZ)->Apply(args);
BENCHMARK(Lucy3d)->Apply(small_args);
BENCHMARK(Gauss3d)->Apply(small_args);
BENCHMARK(LucyChunks3d)->Apply(chunk_args);

}  // namespace

BENCHMARK_MAIN();
