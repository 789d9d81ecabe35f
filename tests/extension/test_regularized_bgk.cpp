// The collision operator defined in tests/extension/regularized_bgk.hpp runs in lbdem's fluid:
// it satisfies lbm::CollisionOperator, conserves mass and momentum, leaves an equilibrium alone,
// removes the ghost moments, and its viscosity is the set one, measured from the decay of the
// 2D Taylor–Green vortex (Taylor & Green 1937: kinetic energy ∝ exp(−4 ν k² t)).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <utility>

#include "lbdem/lbm.hpp"
#include "regularized_bgk.hpp"

namespace {
using namespace lbdem;
using lattice::D2Q9;
using lattice::D3Q19;
using RB2 = extension::RegularizedBGK<D2Q9, double>;

static_assert(lbm::CollisionOperator<RB2, D2Q9, double>);
static_assert(lbm::CollisionOperator<extension::RegularizedBGK<D3Q19, float>, D3Q19, float>);

template <class L>
void moments(const double (&f)[L::Q], double& rho, double (&j)[L::D]) {
  rho = 0;
  for (int a = 0; a < L::D; ++a) j[a] = 0;
  for (int i = 0; i < L::Q; ++i) {
    rho += f[i];
    for (int a = 0; a < L::D; ++a) j[a] += L::c[i][a] * f[i];
  }
}

TEST(ExtensionCollision, RegularizedBgkConservesAndRemovesTheGhostMoments) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  const RB2 op(0.7);
  double f[9], S[9] = {};
  double feq[9], u0[2] = {0.03, -0.02};
  lbm::equilibria<D2Q9, double>(1.0, u0, feq);
  for (int i = 0; i < 9; ++i) f[i] = feq[i] * (1 + noise(rng));
  double rho = 0, j[2];
  moments<D2Q9>(f, rho, j);
  const double u[2] = {j[0] / rho, j[1] / rho};
  op.collide<false>(f, rho, u, S, op.omega());
  double rho1 = 0, j1[2];
  moments<D2Q9>(f, rho1, j1);
  EXPECT_NEAR(rho1, rho, 1e-15);
  EXPECT_NEAR(j1[0], j[0], 1e-15);
  EXPECT_NEAR(j1[1], j[1], 1e-15);
  // A D2Q9 ghost moment (the fourth-order c_x² c_y² minus its equilibrium) is gone after one step.
  lbm::equilibria<D2Q9, double>(rho, u, feq);
  double ghost = 0;
  for (int i = 0; i < 9; ++i) {
    const double cx = D2Q9::c[i][0], cy = D2Q9::c[i][1];
    ghost += (cx * cx * cy * cy - (cx * cx + cy * cy) / 3.0 + 1.0 / 9) * (f[i] - feq[i]);
  }
  EXPECT_NEAR(ghost, 0.0, 1e-15);
  // An equilibrium stays one.
  double g[9];
  lbm::equilibria<D2Q9, double>(1.0, u0, g);
  const double e0 = g[5];
  op.collide<false>(g, 1.0, u0, S, op.omega());
  EXPECT_NEAR(g[5], e0, 1e-16);
}

TEST(ExtensionCollision, RegularizedBgkViscosityFromTaylorGreenDecay) {
  const int N = 48;
  const double u0 = 0.01, k = 2 * std::numbers::pi / N, tau = 0.65;
  lbm::Domain<2> d;
  d.size = {N, N, 1};
  lbm::Fluid<D2Q9, double, RB2, lbm::AA> fluid(d, RB2(tau));
  fluid.initialize([&](index_t x, index_t y, index_t) {
    const double X = k * (double(x) + 0.5), Y = k * (double(y) + 0.5);
    const double p = -u0 * u0 / 4 * (std::cos(2 * X) + std::cos(2 * Y));
    return std::pair{1 + 3 * p, std::array<double, 3>{-u0 * std::cos(X) * std::sin(Y),
                                                      u0 * std::sin(X) * std::cos(Y), 0}};
  });
  auto energy = [&] {
    double e = 0;
    for (const auto& run : fluid.runs())
      for (auto c = run.begin; c < run.end; ++c) {
        const auto m = fluid.macro(c);
        for (auto ua : m.u) e += double(ua) * double(ua);
      }
    return e;
  };
  fluid.run(100);
  const double e1 = energy();
  const int steps = 400;
  fluid.run(steps);
  const double e2 = energy();
  const double nu_measured = std::log(e1 / e2) / (4 * k * k * steps);
  const double nu = (tau - 0.5) / 3;
  std::printf("[regularized-bgk] Taylor-Green 48^2, tau %.2f: nu %.6f measured %.6f (%+.3f %%)\n",
              tau, nu, nu_measured, 100 * (nu_measured / nu - 1));
  EXPECT_NEAR(nu_measured / nu, 1.0, 0.01) << "measured " << nu_measured << ", set " << nu;
}

TEST(ExtensionCollision, RegularizedBgkRefusesTauAtOrBelowHalf) {
  EXPECT_THROW(RB2(0.5), InputError);
}

}  // namespace
