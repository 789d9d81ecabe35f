// Checkpoint and restart of a coupled Solver: N steps in one object against N/2, save, a fresh
// object from the same inputs, load, N/2 more; every population, every particle array and every
// saved record must agree bit for bit. PSM and bounce-back, 2D and 3D, float and double, and
// the paper's model (population limiter, lagged solid velocity, full-step load). And the refusals:
// a truncated or corrupted file, another lattice, real type or particle count.
// The tests run on one OpenMP thread (the two runs share a process and would agree at any fixed
// count; one thread keeps the test independent of the machine).
#include <gtest/gtest.h>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "../support/bitwise_state.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"

namespace {
using namespace lbdem;
using lattice::D2Q9;
using lattice::D3Q19;
using lbdem_test::expect_error_with;
using lbdem_test::scratch_dir;

template <class T, class L>
using PsmModel = solver::Model<T, L, lbm::BGK<L, T>, lbm::AA, dem::PaperLaw,
                               coupling::Psm<coupling::PlaneCut, coupling::WeightTau>>;
template <class T, class L>
using BbModel = solver::Model<T, L, lbm::BGK<L, T>, lbm::AA, dem::PaperLaw,
                              coupling::BounceBack<coupling::ForceWen>>;
using Psm2f = PsmModel<float, D2Q9>;
using Psm3d = PsmModel<double, D3Q19>;
using Bb2d = BbModel<double, D2Q9>;
using Bb3f = BbModel<float, D3Q19>;
using Bb3d = BbModel<double, D3Q19>;
using Bb2f = BbModel<float, D2Q9>;
using Paper2d = solver::PaperModel<double, D2Q9>;

using lbdem_test::OneThread;

/// A closed box (periodic across) of a viscous liquid (ν = 10⁻⁴ m²/s) with a few grains: one
/// resting on the floor, two colliding (in contact across the checkpoint), one falling (the
/// neighbour list is rebuilt). `added_mass`: virtual mass
/// on.
template <class M>
std::unique_ptr<solver::Solver<M>> make_scene(int particles = 4, bool added_mass = false) {
  using S = solver::Solver<M>;
  using T = typename M::real;
  constexpr int D = M::dim;
  using V = Vec<T, D>;
  const double dx = 1.0 / 8192, tau = 0.8, nu = 1e-4;  // Δx = 2^-13 m: the box is exact in float
  const std::array<index_t, 3> n = {24, D == 3 ? 14 : 20, 20};
  dem::Domain<T, D> box;
  lbm::Domain<D> fd;
  for (int a = 0; a < D; ++a) {
    const index_t na = a == D - 1 ? n[2] : n[std::size_t(a)];
    box.lo[a] = T(0), box.hi[a] = T(double(na) * dx);
    box.periodic[std::size_t(a)] = a < D - 1;
    fd.size[std::size_t(a)] = na;
  }
  fd.set(lbm::Face(2 * (D - 1)), lbm::FaceCondition::no_slip());
  fd.set(lbm::Face(2 * (D - 1) + 1), lbm::FaceCondition::no_slip());
  const solver::FluidUnits u{dx, (tau - 0.5) / 3 * dx * dx / nu, 1000};
  auto s = std::make_unique<S>(box, fd, u, solver::detail::collision_for<M>(tau));
  dem::Material<T> mat;
  // the pair's contact lasts ~40 steps and overlaps by ~6 % of the radius (2D: per unit depth)
  mat.density = T(2500), mat.stiffness = T(D == 2 ? 1e4 : 4), mat.restitution = T(0.5);
  mat.tangential_damping_ratio = T(1);
  const int m = s->dem().add_material(mat);
  dem::Wall<T, D> floor;
  floor.point = V::Zero(), floor.normal = V::Unit(D - 1), floor.material = m;
  s->dem().add_wall(floor);
  const T r = T(2.5 * dx), mid = T(7 * dx);
  const auto at = [&](double x, double z) {
    V p = V::Constant(mid);
    p[0] = T(x * dx), p[D - 1] = T(z * dx);
    return p;
  };
  const auto vel = [&](double vx, double vz) {
    V v = V::Zero();
    v[0] = T(vx), v[D - 1] = T(vz);
    return v;
  };
  // positions in cells: on the floor (a hair above it), a colliding pair, one falling
  const std::array<std::pair<V, V>, 4> grains = {{{at(3.5, 2.55), vel(0, 0)},
                                                  {at(8, 7.5), vel(0.05, 0)},
                                                  {at(13.02, 7.5), vel(-0.05, 0)},
                                                  {at(19, 12), vel(0, -0.2)}}};
  for (int k = 0; k < particles; ++k)
    s->dem().add_particle(grains[std::size_t(k)].first, grains[std::size_t(k)].second, r, m);
  s->gravity = -T(9.81) * V::Unit(D - 1);
  if (added_mass) s->settings.added_mass_coefficient = 0.5;
  s->settings.min_cells_per_diameter = 4;  // six cells across: no resolution warning
  return s;
}

/// N steps straight against N/2, save, a fresh scene, load, N/2: the same bits.
template <class M>
void expect_bitwise_restart(const std::string& name, long steps, bool added_mass = false) {
  const auto dir = scratch_dir(name);
  auto straight = make_scene<M>(4, added_mass);
  straight->run(steps);
  {
    auto first = make_scene<M>(4, added_mass);
    first->run(steps / 2);
    EXPECT_GT(first->dem().contact_count(), 0) << "the checkpoint must hold contact histories";
    first->save_checkpoint(dir / "half.ckp");
  }
  auto resumed = make_scene<M>(4, added_mass);
  resumed->load_checkpoint(dir / "half.ckp");
  EXPECT_EQ(resumed->steps(), steps / 2);
  resumed->run(steps - steps / 2);
  EXPECT_EQ(resumed->steps(), straight->steps());
  EXPECT_EQ(resumed->time(), straight->time());
  lbdem_test::expect_same_populations(resumed->fluid(), straight->fluid());
  lbdem_test::expect_same_particles(resumed->dem().particles, straight->dem().particles);
  EXPECT_EQ(resumed->dem().step_count(), straight->dem().step_count());
  EXPECT_EQ(resumed->dem().neighbors().builds(), straight->dem().neighbors().builds());
  EXPECT_GT(straight->dem().neighbors().builds(), 1) << "the scene must rebuild its list";
  // Every record (contact histories, the coupling's marking, the staging arrays) at once.
  straight->save_checkpoint(dir / "straight.ckp");
  resumed->save_checkpoint(dir / "resumed.ckp");
  EXPECT_TRUE(lbdem_test::file_bytes(dir / "straight.ckp") ==
              lbdem_test::file_bytes(dir / "resumed.ckp"))
      << "the checkpoints of the two runs differ";
}

using SolverCheckpoint = OneThread;

TEST_F(SolverCheckpoint, PsmFloat2dRestartsBitwise) { expect_bitwise_restart<Psm2f>("psm2f", 40); }
TEST_F(SolverCheckpoint, PsmDouble3dWithVirtualMassRestartsBitwise) {
  expect_bitwise_restart<Psm3d>("psm3d", 30, true);
}
TEST_F(SolverCheckpoint, BounceBackDouble2dRestartsBitwise) {
  expect_bitwise_restart<Bb2d>("bb2d", 40);
}
TEST_F(SolverCheckpoint, BounceBackFloat3dRestartsBitwise) {
  expect_bitwise_restart<Bb3f>("bb3f", 60);
}
TEST_F(SolverCheckpoint, BounceBackDouble3dRestartsBitwise) {
  expect_bitwise_restart<Bb3d>("bb3d", 60);
}
TEST_F(SolverCheckpoint, BounceBackFloat2dRestartsBitwise) {
  expect_bitwise_restart<Bb2f>("bb2f", 30);
}
TEST_F(SolverCheckpoint, PaperModel2dRestartsBitwise) {
  expect_bitwise_restart<Paper2d>("paper2d", 40);
}

/// A checkpoint of `M` after a few steps, its path.
template <class M>
std::filesystem::path checkpoint_of(const std::string& name, int particles = 4) {
  const auto path = scratch_dir(name) / "state.ckp";
  auto s = make_scene<M>(particles);
  s->run(4);
  s->save_checkpoint(path);
  return path;
}

TEST_F(SolverCheckpoint, RefusesATruncatedFile) {
  const auto path = checkpoint_of<Psm2f>("truncated");
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 100);
  auto s = make_scene<Psm2f>();
  expect_error_with<InputError>([&] { s->load_checkpoint(path); }, "truncated");
}

TEST_F(SolverCheckpoint, RefusesAFlippedByte) {
  const auto path = checkpoint_of<Psm2f>("flipped");
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    const auto at = static_cast<std::streamoff>(std::filesystem::file_size(path) / 2);
    f.seekg(at);
    char c = 0;
    f.get(c);
    f.seekp(at);
    f.put(static_cast<char>(c ^ 0x10));
  }
  auto s = make_scene<Psm2f>();
  expect_error_with<InputError>([&] { s->load_checkpoint(path); }, "corrupt");
}

TEST_F(SolverCheckpoint, RefusesAnotherLattice) {
  const auto path = checkpoint_of<Bb3f>("lattice");
  auto s = make_scene<Bb2d>();
  expect_error_with<InputError>([&] { s->load_checkpoint(path); },
                                "lattice: the checkpoint has D3Q19, this solver D2Q9");
}

TEST_F(SolverCheckpoint, RefusesAnotherRealType) {
  const auto path = checkpoint_of<Psm2f>("real");
  auto s = make_scene<Paper2d>();
  expect_error_with<InputError>([&] { s->load_checkpoint(path); },
                                "real type: the checkpoint has float32, this solver float64");
}

TEST_F(SolverCheckpoint, RefusesAnotherParticleCount) {
  const auto path = checkpoint_of<Psm3d>("count", 4);
  auto s = make_scene<Psm3d>(3);
  expect_error_with<InputError>([&] { s->load_checkpoint(path); },
                                "particles: the checkpoint has 4, this solver 3");
}

TEST_F(SolverCheckpoint, RefusesAnotherPolicySet) {
  const auto path = checkpoint_of<Bb2d>("policies");
  auto s = make_scene<Paper2d>();
  expect_error_with<InputError>([&] { s->load_checkpoint(path); },
                                "policies: the checkpoint has coupling bounce-back");
}

}  // namespace
