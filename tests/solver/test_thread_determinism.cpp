// Results do not depend on the number of threads: a coupled run on one thread and on two gives
// bitwise the same populations, particle positions, velocities, spins and hydrodynamic loads, for
// every coupling scheme. The scenes are large enough that every loop forks: the fluid sweep and
// the monitor (32³ and 160² cells, above serial_work_threshold), the PSM's force reduction (about
// 400 entries per sphere, 64 spheres) and bounce-back's link passes (64 particles × 512).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"
#include "lbdem/solver/paper_model.hpp"
#include "scenes.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {
using namespace lbdem;
using lattice::D2Q9;
using lattice::D3Q19;

constexpr double kTau = 0.8, kDx = 1e-3, kNu = 1e-6;

template <class M>
auto make_collision(double tau) {
  if constexpr (requires { M::make_collision(tau); })
    return M::make_collision(tau);
  else
    return typename M::collision(tau);
}

/// Everything a step carries to the next, as raw bytes, in named parts.
struct State {
  std::vector<unsigned char> bytes;
  std::vector<std::pair<std::string, std::size_t>> parts;  ///< name, end offset
  template <class V>
  void add(const std::string& name, const V& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(v[0]));
    parts.emplace_back(name, bytes.size());
  }
  /// The parts in which two states differ.
  [[nodiscard]] std::string differences(const State& o) const {
    std::string out;
    std::size_t begin = 0;
    for (const auto& [name, end] : parts) {
      if (std::memcmp(bytes.data() + begin, o.bytes.data() + begin, end - begin) != 0)
        out += " " + name;
      begin = end;
    }
    return out;
  }
};

/// A periodic box of n^D cells with a lattice of k^D moving, spinning particles of radius
/// 0.45 n/k cells (gaps of about one cell), run for `steps` fluid steps on `threads` threads.
template <class M>
State run(int threads, int n, int k, int steps) {
  constexpr int D = M::lattice::D;
  using vec = Vec<double, D>;
#if defined(_OPENMP)
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  dem::Domain<double, D> box;
  box.lo = vec::Zero();
  box.hi = vec::Constant(n * kDx);
  for (int a = 0; a < D; ++a) box.periodic[std::size_t(a)] = true;
  lbm::Domain<D> fd;
  for (int a = 0; a < D; ++a) fd.size[std::size_t(a)] = n;
  for (int f = 0; f < 2 * D; ++f) fd.set(lbm::Face(f), lbm::FaceCondition::periodic());
  const double dt = (kTau - 0.5) / 3 * kDx * kDx / kNu;
  solver::Solver<M> s(box, fd, {kDx, dt, 1000}, make_collision<M>(kTau));
  dem::Material<double> glass;
  glass.density = 2500;
  glass.stiffness = 1e-3;  // soft: one DEM step of the fluid's step is stable
  glass.restitution = 0.5;
  const int mat = s.dem().add_material(glass);
  const double spacing = double(n) / k, speed = 0.01 * kDx / dt;  // 0.01 lattice units
  int id = 0;
  const int count = D == 3 ? k * k * k : k * k;
  for (int p = 0; p < count; ++p, ++id) {
    vec x, v;
    int rest = p;
    for (int a = 0; a < D; ++a) {
      const int i = rest % k;
      rest /= k;
      x[a] = (spacing * (i + 0.5) + 0.13 * a + 0.07 * (p % 3)) * kDx;
      v[a] = speed * (((p * 7 + a * 3) % 5) - 2) / 2.0;
    }
    s.dem().add_particle(x, v, 0.45 * spacing * kDx, mat);
    s.dem().particles.set_omega(id, dem::Ang<double, D>::Constant(0.5 * speed / kDx));
  }
  s.settings.min_cells_per_diameter = 4;
  s.run(steps);
  State st;
  const auto& fluid = s.fluid();
  st.add("populations", std::vector<double>(fluid.data(), fluid.data() + fluid.data_size()));
  const auto& P = s.dem().particles;
  for (int a = 0; a < D; ++a) {
    const std::string axis = std::to_string(a);
    st.add("x" + axis, P.x[std::size_t(a)]);
    st.add("v" + axis, P.v[std::size_t(a)]);
    st.add("f_ext" + axis, P.f_ext[std::size_t(a)]);
  }
  for (int a = 0; a < dem::rot_dim<D>; ++a) {
    const std::string axis = std::to_string(a);
    st.add("w" + axis, P.w[std::size_t(a)]);
    st.add("t_ext" + axis, P.t_ext[std::size_t(a)]);
  }
  return st;
}

template <class M>
void expect_thread_independent(int n, int k, int steps) {
  const int before = thread_count();
  const State one = run<M>(1, n, k, steps);
  const State two = run<M>(2, n, k, steps);
#if defined(_OPENMP)
  omp_set_num_threads(before);
#endif
  ASSERT_EQ(one.bytes.size(), two.bytes.size());
  EXPECT_EQ(one.differences(two), "") << "1 and 2 threads differ in these arrays";
}

template <class Coupling, class L = D3Q19>
using Bgk = solver::Model<double, L, lbm::BGK<L, double>, lbm::AA, dem::PaperLaw, Coupling>;
using namespace coupling;

TEST(ThreadDeterminism, NobleTorczynskiEpsilon) {
  expect_thread_independent<Bgk<Psm<PlaneCut, WeightLinear, SolidNobleTorczynski>>>(32, 4, 12);
}
TEST(ThreadDeterminism, NobleTorczynskiTauWeighting) {
  expect_thread_independent<Bgk<Psm<PlaneCut, WeightTau, SolidNobleTorczynski>>>(32, 4, 12);
}
TEST(ThreadDeterminism, Superposition) {
  expect_thread_independent<Bgk<Psm<PlaneCut, WeightTau, SolidSuperposition>>>(32, 4, 12);
}
TEST(ThreadDeterminism, EdgeLengthOneParticlePerCell) {
  expect_thread_independent<Bgk<Psm<EdgeLength, WeightTau, SolidNobleTorczynski, true>>>(32, 4, 12);
}
TEST(ThreadDeterminism, PaperModel) {
  expect_thread_independent<solver::PaperModel<double, D3Q19>>(32, 4, 12);
}
TEST(ThreadDeterminism, BounceBackWen) {
  expect_thread_independent<Bgk<BounceBack<ForceWen>>>(32, 4, 12);
}
TEST(ThreadDeterminism, BounceBackLadd) {
  expect_thread_independent<Bgk<BounceBack<ForceLadd>>>(32, 4, 12);
}
TEST(ThreadDeterminism, PaperModel2D) {
  expect_thread_independent<solver::PaperModel<double, D2Q9>>(160, 8, 12);
}
TEST(ThreadDeterminism, NobleTorczynski2D) {
  expect_thread_independent<Bgk<Psm<PlaneCut, WeightTau, SolidNobleTorczynski>, D2Q9>>(160, 8, 12);
}

}  // namespace
