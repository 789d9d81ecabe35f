// Checkpoint and restart of a dry DEM system: N steps in one system against N/2, save, a fresh
// system from the same inputs, load, N/2 more; every particle array and every saved record
// (neighbour list, contact histories, wall contacts, shadow-correction carry) bit for bit.
// Frictional grains in a box with a moving lid, 2D float and 3D double; an elastic gas with the
// shadow-corrected integrator. One OpenMP thread (the test's result must not depend on the
// machine's thread count).
#include <gtest/gtest.h>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include <memory>
#include <random>
#include <string>

#include "../support/bitwise_state.hpp"
#include "lbdem/dem.hpp"

namespace {
using namespace lbdem;
using lbdem_test::expect_error_with;
using lbdem_test::scratch_dir;

using Elastic = dem::ContactLaw<dem::Hooke, dem::NoDamping, dem::NoTangential, dem::NoRolling>;
using Grains2f = dem::Model<float, 2, dem::PaperLaw>;
using Grains3d = dem::Model<double, 3, dem::PaperLaw>;
using Gas2d = dem::Model<double, 2, Elastic, dem::ShadowCorrectedVerlet>;

class DemCheckpoint : public lbdem_test::OneThread {};

/// `side`^D grains of 1 mm radius, 0.5 mm apart, with random velocities; bounded: a box of walls
/// whose lid moves down at `lid_speed`, gravity, friction; periodic: an elastic gas.
template <class M>
std::unique_ptr<dem::System<M>> make_system(int side, bool periodic, double lid_speed = 0) {
  using T = typename M::real;
  constexpr int D = M::dim;
  using V = Vec<T, D>;
  const T r = T(1e-3), L = T(side) * T(2.5e-3);
  dem::Domain<T, D> box;
  box.lo = V::Zero(), box.hi = V::Constant(L);
  for (auto& p : box.periodic) p = periodic;
  auto s = std::make_unique<dem::System<M>>(box);
  dem::Material<T> m;
  // stiff enough that the fastest impacts overlap by a few % of the radius (2D: per unit depth)
  m.density = T(2500), m.stiffness = T(D == 2 ? 1e8 : 1e5);
  m.restitution = periodic ? T(1) : T(0.5);
  const int id = s->add_material(m);
  if (!periodic) {
    s->add_box(V::Zero(), V::Constant(L), id);
    s->wall(2 * D - 1).velocity = -T(lid_speed) * V::Unit(D - 1);  // the lid comes down
    s->gravity = -T(9.81) * V::Unit(D - 1);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  const T a = L / T(side);
  int count = 1;
  for (int d = 0; d < D; ++d) count *= side;
  for (int k = 0; k < count; ++k) {
    V x, v;
    for (int c = 0, q = k; c < D; ++c, q /= side) x[c] = (T(q % side) + T(0.5)) * a;
    for (int c = 0; c < D; ++c) v[c] = T(u(rng));
    s->add_particle(x, v, r, id);
  }
  s->settings.warn_small_step = false;
  return s;
}

template <class M>
void expect_bitwise_restart(const std::string& name, int side, bool periodic, long steps) {
  using T = typename M::real;
  const auto dir = scratch_dir(name);
  T dt = 0;
  {
    auto probe = make_system<M>(side, periodic);
    probe->initialize();
    dt = probe->step_limits().contact_time / T(20);
  }
  // the lid travels a tenth of the box
  const double lid = periodic ? 0 : 0.1 * double(side) * 2.5e-3 / (double(steps) * double(dt));
  auto straight = make_system<M>(side, periodic, lid);
  straight->run(dt, steps);
  {
    auto first = make_system<M>(side, periodic, lid);
    first->run(dt, steps / 2);
    io::CheckpointWriter w(dir / "half.ckp", "dem-test", 1);
    first->save(w, "dem");
    w.commit();
  }
  auto resumed = make_system<M>(side, periodic, lid);
  resumed->load(io::CheckpointReader(dir / "half.ckp", "dem-test"), "dem");
  EXPECT_EQ(resumed->step_count(), steps / 2);
  resumed->run(dt, steps - steps / 2);
  EXPECT_EQ(resumed->step_count(), straight->step_count());
  EXPECT_EQ(resumed->time(), straight->time());
  lbdem_test::expect_same_particles(resumed->particles, straight->particles);
  EXPECT_GT(straight->neighbors().builds(), 2) << "the scene must rebuild its list";
  EXPECT_GT(straight->contact_count(), 0) << "the scene must end with contacts";
  EXPECT_EQ(resumed->neighbors().builds(), straight->neighbors().builds());
  for (int w = 0; w < straight->wall_count(); ++w)
    EXPECT_TRUE(resumed->wall(w).point == straight->wall(w).point) << "wall " << w;
  for (const auto* s : {straight.get(), resumed.get()}) {
    io::CheckpointWriter w(dir / (s == straight.get() ? "straight.ckp" : "resumed.ckp"), "dem-test",
                           1);
    s->save(w, "dem");
    w.commit();
  }
  EXPECT_TRUE(lbdem_test::file_bytes(dir / "straight.ckp") ==
              lbdem_test::file_bytes(dir / "resumed.ckp"))
      << "the checkpoints of the two runs differ";
}

TEST_F(DemCheckpoint, FrictionalGrains2dFloatRestartBitwise) {
  expect_bitwise_restart<Grains2f>("grains2f", 5, false, 600);
}
TEST_F(DemCheckpoint, FrictionalGrains3dDoubleRestartBitwise) {
  expect_bitwise_restart<Grains3d>("grains3d", 4, false, 600);
}
TEST_F(DemCheckpoint, ShadowCorrectedGasRestartsBitwise) {
  expect_bitwise_restart<Gas2d>("gas2d", 6, true, 600);
}

TEST_F(DemCheckpoint, RefusesAnotherParticleCountOrRealType) {
  const auto path = scratch_dir("dem_refusals") / "state.ckp";
  {
    auto s = make_system<Grains3d>(4, false);
    s->initialize();
    io::CheckpointWriter w(path, "dem-test", 1);
    s->save(w, "dem");
    w.commit();
  }
  const io::CheckpointReader r(path, "dem-test");
  auto fewer = make_system<Grains3d>(3, false);
  expect_error_with<InputError>([&] { fewer->load(r, "dem"); },
                                "particles: the checkpoint has 64, this system 27");
  auto flat = make_system<Grains2f>(8, false);
  expect_error_with<InputError>([&] { flat->load(r, "dem"); },
                                "dimension: the checkpoint has 3, this system 2");
  using Grains3f = dem::Model<float, 3, dem::PaperLaw>;
  auto single = make_system<Grains3f>(4, false);
  expect_error_with<InputError>([&] { single->load(r, "dem"); },
                                "real type: the checkpoint has float64, this system float32");
}

}  // namespace
