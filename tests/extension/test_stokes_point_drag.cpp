// The coupling scheme defined in tests/extension/stokes_point_drag.hpp runs in lbdem's Solver:
// a small heavy particle launched through air at rest slows as v0 exp(−t/τ_p), the Stokes
// response time τ_p = ρ_s d²/(18 μ) (Stokes 1851; e.g. Crowe et al., Multiphase Flows with
// Droplets and Particles, §4.3), while the one-way scheme leaves the fluid at rest; a resolved
// particle is refused by the scheme's own check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../support/periodic_box.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"
#include "stokes_point_drag.hpp"

namespace {
using namespace lbdem;
using lattice::D3Q19;
using Model = solver::Model<double, D3Q19, lbm::BGK<D3Q19, double>, lbm::AA, dem::PaperLaw,
                            extension::StokesPointDrag>;

constexpr int kBox = 8;
constexpr double kDx = 1e-4, kNu = 1.5e-5, kRhoF = 1.2, kTau = 0.8;  // air, Δx = 0.1 mm

struct Scene {
  solver::Solver<Model> s;
  explicit Scene(double diameter)
      : s(box(), fluid_domain(), {kDx, (kTau - 0.5) / 3 * kDx * kDx / kNu, kRhoF},
          lbm::BGK<D3Q19, double>(kTau)) {
    dem::Material<double> m;
    m.density = 2500;
    m.stiffness = 1e-3;
    const int mat = s.dem().add_material(m);
    const double c = kBox * kDx / 2;
    s.dem().add_particle(Vec<double, 3>(c, c, c), Vec<double, 3>(0.01, 0, 0), diameter / 2, mat);
  }
  static dem::Domain<double, 3> box() { return lbdem_test::periodic_dem_box(kBox, kDx); }
  static lbm::Domain<3> fluid_domain() { return lbdem_test::periodic_fluid_domain(kBox); }
};

TEST(ExtensionCoupling, PointParticleRelaxesAtTheStokesResponseTime) {
  const double d = 0.5 * kDx;
  Scene sc(d);
  sc.s.initialize();
  const double tau_p = 2500 * d * d / (18 * kRhoF * kNu);
  const int steps = 300;
  sc.s.run(steps);
  const double t = sc.s.time();
  ASSERT_GT(t / tau_p, 0.5);  // the decay is measured over a good part of τ_p
  const double v = sc.s.dem().particles.velocity(0)[0];
  const double expected = 0.01 * std::exp(-t / tau_p);
  std::printf("[stokes-point-drag] t/tau_p %.3f: v %.6e m/s, Stokes %.6e m/s (%+.3f %%)\n",
              t / tau_p, v, expected, 100 * (v / expected - 1));
  EXPECT_NEAR(v / expected, 1.0, 0.01)
      << "v " << v << " m/s, Stokes " << expected << " m/s, t/tau_p " << t / tau_p;
  // One way: the fluid is still at rest.
  double umax = 0;
  for (const auto& run : sc.s.fluid().runs())
    for (auto c = run.begin; c < run.end; ++c)
      for (double ua : sc.s.fluid().macro(c).u) umax = std::max(umax, std::abs(ua));
  EXPECT_EQ(umax, 0.0);
}

TEST(ExtensionCoupling, PointDragRefusesResolvedParticles) {
  Scene sc(3 * kDx);
  try {
    sc.s.initialize();
    FAIL() << "a particle of 3 cells per diameter was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point-particle drag needs at most 1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
