// Checkpoint and restart of a fluid alone: N steps against N/2, save, a fresh fluid from the same
// inputs, load, N/2 more; the populations, the parity, the step and the monitor's and limiter's
// records bit for bit. A lid-driven cavity in 2D (float, with the population limiter and a body
// force) and a 3D channel (double, TRT, the monitor keeping its last good state); and the
// refusals of another grid or real type. One OpenMP thread.
#include <gtest/gtest.h>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include <cmath>
#include <string>

#include "../support/bitwise_state.hpp"
#include "lbdem/lbm.hpp"

namespace {
using namespace lbdem;
using lattice::D2Q9;
const auto quiet = set_warning_handler([](const std::string&) {});  // the speed warning
using lattice::D3Q19;
using lbdem_test::expect_error_with;
using lbdem_test::scratch_dir;

using Cavity2f = lbm::Fluid<D2Q9, float, lbm::BGK<D2Q9, float>, lbm::AA, lbm::GuoForce<float, 2>,
                            lbm::NoHook, lbm::PopulationLimiter>;
using Channel3d = lbm::Fluid<D3Q19, double, lbm::TRT<D3Q19, double>>;

class FluidCheckpoint : public lbdem_test::OneThread {};

lbm::Domain<2> cavity(index_t n) {
  lbm::Domain<2> d;
  d.size = {n, n};
  d.set(lbm::Face::x_lo, lbm::FaceCondition::no_slip());
  d.set(lbm::Face::x_hi, lbm::FaceCondition::no_slip());
  d.set(lbm::Face::y_lo, lbm::FaceCondition::no_slip());
  d.set(lbm::Face::y_hi, lbm::FaceCondition::moving_wall({0.1, 0, 0}));
  return d;
}
Cavity2f make_cavity(index_t n = 24) {
  Cavity2f f(cavity(n), lbm::BGK<D2Q9, float>(0.51), lbm::GuoForce<float, 2>{{1e-5f, -2e-5f}});
  lbm::MonitorSettings m;
  m.every = 7;
  m.warn_speed = 0.15;  // the start exceeds it: the warning flag is part of the state
  f.set_monitor(m);
  // a checkerboard of ±0.2: far from equilibrium at τ ≈ 1/2, so that the limiter acts
  f.initialize([](index_t x, index_t y, index_t) {
    return std::pair{1.0, std::array<double, 3>{(x + y) % 2 ? 0.2 : -0.2, 0, 0}};
  });
  return f;
}

lbm::Domain<3> channel() {
  lbm::Domain<3> d;
  d.size = {16, 10, 12};
  d.set(lbm::Face::x_lo, lbm::FaceCondition::velocity_inlet({0.04, 0, 0}));
  d.set(lbm::Face::x_hi, lbm::FaceCondition::pressure(1.0));
  d.set(lbm::Face::z_lo, lbm::FaceCondition::no_slip());
  d.set(lbm::Face::z_hi, lbm::FaceCondition::no_slip());
  d.solid = [](index_t x, index_t y, index_t z) {  // a block in the flow
    return x >= 6 && x < 9 && y >= 3 && y < 6 && z >= 4 && z < 8;
  };
  return d;
}
Channel3d make_channel() {
  Channel3d f(channel(), lbm::TRT<D3Q19, double>(0.6));
  lbm::MonitorSettings m;
  m.every = 5;
  m.keep_last_good = true;
  f.set_monitor(m);
  f.initialize([](index_t x, index_t y, index_t z) {
    return std::pair{1.0 + 0.01 * std::sin(0.3 * double(x + 2 * y + 3 * z)),
                     std::array<double, 3>{0.03, 0.005 * double(y % 3), 0}};
  });
  return f;
}

template <class F, class Make>
void expect_bitwise_restart(const std::string& name, Make make, long steps) {
  const auto dir = scratch_dir(name);
  F straight = make();
  straight.run(steps);
  {
    F first = make();
    first.run(steps / 2);
    io::CheckpointWriter w(dir / "half.ckp", "fluid-test", 1);
    first.save(w, "fluid");
    w.commit();
  }
  F resumed = make();
  resumed.load(io::CheckpointReader(dir / "half.ckp", "fluid-test"), "fluid");
  resumed.run(steps - steps / 2);
  lbdem_test::expect_same_populations(resumed, straight);
  EXPECT_EQ(resumed.last_max_speed(), straight.last_max_speed());
  for (const F* f : {&straight, &resumed}) {
    io::CheckpointWriter w(dir / (f == &straight ? "straight.ckp" : "resumed.ckp"), "fluid-test",
                           1);
    f->save(w, "fluid");
    w.commit();
  }
  EXPECT_TRUE(lbdem_test::file_bytes(dir / "straight.ckp") ==
              lbdem_test::file_bytes(dir / "resumed.ckp"))
      << "the checkpoints of the two runs differ";
}

TEST_F(FluidCheckpoint, LimitedCavity2dFloatRestartsBitwise) {
  expect_bitwise_restart<Cavity2f>(
      "cavity2f", [] { return make_cavity(); }, 61);
  Cavity2f f = make_cavity();
  f.run(61);
  EXPECT_GT(f.limiter_total().cells, 0) << "the scene must exercise the limiter";
}
TEST_F(FluidCheckpoint, Channel3dDoubleWithLastGoodStateRestartsBitwise) {
  expect_bitwise_restart<Channel3d>(
      "channel3d", [] { return make_channel(); }, 33);
}

TEST_F(FluidCheckpoint, RefusesAnotherGridOrRealType) {
  const auto path = scratch_dir("fluid_refusals") / "state.ckp";
  {
    Cavity2f f = make_cavity();
    f.run(3);
    io::CheckpointWriter w(path, "fluid-test", 1);
    f.save(w, "fluid");
    w.commit();
  }
  const io::CheckpointReader r(path, "fluid-test");
  Cavity2f bigger = make_cavity(26);
  expect_error_with<InputError>([&] { bigger.load(r, "fluid"); },
                                "grid: the checkpoint has 24 x 24, this fluid 26 x 26");
  using Cavity2d = lbm::Fluid<D2Q9, double, lbm::BGK<D2Q9, double>, lbm::AA,
                              lbm::GuoForce<double, 2>, lbm::NoHook, lbm::PopulationLimiter>;
  Cavity2d dbl(cavity(24), lbm::BGK<D2Q9, double>(0.52));
  expect_error_with<InputError>([&] { dbl.load(r, "fluid"); },
                                "real type: the checkpoint has float32, this fluid float64");
  Channel3d other = make_channel();
  expect_error_with<InputError>([&] { other.load(r, "fluid"); },
                                "lattice: the checkpoint has D2Q9, this fluid D3Q19");
}

}  // namespace
