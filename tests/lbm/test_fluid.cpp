// The Fluid: grid indexing, the two streaming patterns giving the same fields on every boundary
// kind, exact solutions for Couette (moving wall), free-slip plug flow and a velocity-inlet
// channel, mass conservation in closed boxes, and domain input checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lbdem/lbm.hpp"
#include "support.hpp"

namespace {

using namespace lbdem;
using namespace lbdem::lbm;
using lattice::D2Q9;
using lattice::D3Q19;
using lattice::D3Q27;

TEST(Grid, CellAndCoordsAreInverse) {
  const Grid<3> g({5, 4, 3});
  for (index_t z = -1; z <= 3; ++z)
    for (index_t y = -1; y <= 4; ++y)
      for (index_t x = -1; x <= 5; ++x) {
        const auto p = g.coords(g.cell(x, y, z));
        EXPECT_EQ(p[0], x);
        EXPECT_EQ(p[1], y);
        EXPECT_EQ(p[2], z);
      }
  EXPECT_EQ(g.cell(1, 0, 0) - g.cell(0, 0, 0), g.offset(1, 0, 0));
  EXPECT_EQ(g.stride() % Grid<3>::align_elems, 0);
  const Grid<2> g2({7, 3, 99});
  EXPECT_EQ(g2.size(2), 1);
  EXPECT_EQ(g2.coords(g2.cell(6, 2))[1], 2);
}

/// A 2D scene with every boundary kind: parabolic velocity inlet, pressure outlet, no-slip
/// bottom, moving lid, and a solid block from the geometry callback.
Domain<2> all_kinds_2d() {
  Domain<2> d;
  d.size = {40, 24, 1};
  d.set(Face::x_lo, FaceCondition::velocity_inlet([](index_t, index_t y, index_t) {
          const double s = (y + 0.5) / 24.0;
          return std::array<double, 3>{0.04 * s * (1 - s) * 4, 0, 0};
        }));
  d.set(Face::x_hi, FaceCondition::pressure(1.0));
  d.set(Face::y_lo, FaceCondition::no_slip());
  d.set(Face::y_hi, FaceCondition::moving_wall({0.03, 0, 0}));
  d.solid = [](index_t x, index_t y, index_t) { return x >= 12 && x < 16 && y >= 6 && y < 12; };
  return d;
}

template <class Fa, class Fb>
double max_field_difference(const Fa& a, const Fb& b) {
  double diff = 0;
  const auto& g = a.grid();
  for (index_t z = 0; z < g.size(2); ++z)
    for (index_t y = 0; y < g.size(1); ++y)
      for (index_t x = 0; x < g.size(0); ++x) {
        const index_t c = g.cell(x, y, z);
        if (!a.is_fluid(c)) continue;
        const auto ma = a.macro(c);
        const auto mb = b.macro(c);
        diff = std::max(diff, std::abs(double(ma.rho - mb.rho)));
        for (std::size_t k = 0; k < ma.u.size(); ++k)
          diff = std::max(diff, std::abs(double(ma.u[k] - mb.u[k])));
      }
  return diff;
}

template <class C, class T = typename C::real_type>
void expect_patterns_agree_2d(C c, double tol) {
  using L = typename C::lattice_type;
  Fluid<L, T, C, AA, GuoForce<T, 2>> aa(all_kinds_2d(), c, GuoForce<T, 2>{{T(1e-6), T(-2e-6)}});
  Fluid<L, T, C, TwoGrid, GuoForce<T, 2>> tg(all_kinds_2d(), c,
                                             GuoForce<T, 2>{{T(1e-6), T(-2e-6)}});
  for (int k = 0; k < 3; ++k) {
    aa.run(101);  // odd counts: compare in both AA parities
    tg.run(101);
    EXPECT_LE(max_field_difference(aa, tg), tol) << C::name << " after " << aa.steps();
  }
  EXPECT_GT(std::abs(double(aa.velocity(30, 12)[0])), 1e-3);  // the flow did develop
}

TEST(StreamingPatterns, AAAndTwoGridAgreeOnEveryBoundaryKind2D) {
  expect_patterns_agree_2d(BGK<D2Q9, double>(0.6), 1e-14);
  expect_patterns_agree_2d(TRT<D2Q9, double>(0.6), 1e-14);
  expect_patterns_agree_2d(MRT<D2Q9, double>(0.6), 1e-14);
  expect_patterns_agree_2d(Smagorinsky<BGK<D2Q9, double>>(BGK<D2Q9, double>(0.6), 0.1), 1e-14);
  expect_patterns_agree_2d(BGK<D2Q9, float>(0.6), 1e-6);
}

template <class L, class C>
void expect_patterns_agree_3d(C c) {
  auto dom = [] {
    Domain<3> d;
    d.size = {12, 10, 8};
    d.set(Face::y_lo, FaceCondition::no_slip());
    d.set(Face::y_hi, FaceCondition::moving_wall({0.05, 0, 0.02}));
    d.set(Face::z_lo, FaceCondition::free_slip()).set(Face::z_hi, FaceCondition::free_slip());
    d.solid = [](index_t x, index_t y, index_t z) {
      return (x - 6) * (x - 6) + (y - 4) * (y - 4) + (z - 4) * (z - 4) < 6;
    };
    return d;
  };
  Fluid<L, double, C, AA> aa(dom(), c);
  Fluid<L, double, C, TwoGrid> tg(dom(), c);
  aa.run(151);
  tg.run(151);
  EXPECT_LE(max_field_difference(aa, tg), 1e-14) << L::name << " " << C::name;
  EXPECT_GT(std::abs(aa.velocity(2, 8, 4)[0]), 1e-3);
}

TEST(StreamingPatterns, AAAndTwoGridAgree3D) {
  expect_patterns_agree_3d<D3Q19>(BGK<D3Q19, double>(0.7));
  expect_patterns_agree_3d<D3Q19>(MRT<D3Q19, double>(0.7));
  expect_patterns_agree_3d<D3Q27>(TRT<D3Q27, double>(0.7));
}

template <class S>
double couette_error() {
  // Plane Couette flow: no-slip at y = -1/2, wall moving at U at y = H - 1/2.
  // Analytic u = U (y + 1/2)/H; linear profiles are exact with half-way bounce-back.
  const int H = 12;
  const double U = 0.05;
  Domain<2> d;
  d.size = {1, H, 1};
  d.set(Face::y_lo, FaceCondition::no_slip())
      .set(Face::y_hi, FaceCondition::moving_wall({U, 0, 0}));
  Fluid<D2Q9, double, BGK<D2Q9, double>, S> f(d, BGK<D2Q9, double>(0.9));
  lbdem_test::run_to_steady(
      f, [&] { return f.velocity(0, H / 2)[0]; }, 1e-13, 100000);
  double err = 0;
  for (int y = 0; y < H; ++y)
    err = std::max(err, std::abs(f.velocity(0, y)[0] - U * (y + 0.5) / H));
  return err / U;
}

TEST(Boundaries, MovingWallGivesExactCouetteFlow) {
  EXPECT_LT(couette_error<AA>(), 1e-9);
  EXPECT_LT(couette_error<TwoGrid>(), 1e-9);
}

TEST(Boundaries, FreeSlipWallsLeaveAPlugFlowUnsheared) {
  // A body force between free-slip walls accelerates the fluid uniformly: u(t) = F t / rho in
  // every cell, with no boundary layer (zero wall shear); the Guo velocity reads F (t + 1/2).
  Domain<2> d;
  d.size = {3, 10, 1};
  d.set(Face::y_lo, FaceCondition::free_slip()).set(Face::y_hi, FaceCondition::free_slip());
  const double F = 1e-5;
  Fluid<D2Q9, double, TRT<D2Q9, double>, AA, GuoForce<double, 2>> f(d, TRT<D2Q9, double>(0.7),
                                                                    GuoForce<double, 2>{{F, 0}});
  f.run(500);
  for (int y = 0; y < 10; ++y) {
    EXPECT_NEAR(f.velocity(1, y)[0], F * 500.5, 1e-12)
        << "y = " << y;  // j = F t, u = (j + F/2)/rho
    EXPECT_NEAR(f.velocity(1, y)[1], 0, 1e-14);
  }
}

TEST(Boundaries, VelocityInletFeedsAFullyDevelopedChannel) {
  // Parabolic velocity inlet (non-equilibrium extrapolation at the ghost node x = -1), pressure
  // outlet, no-slip walls: the profile stays the Poiseuille parabola down the channel.
  const int H = 16, L = 32;
  const double umax = 0.02;
  auto parabola = [=](double y) {
    const double s = (y + 0.5) / H;
    return 4 * umax * s * (1 - s);
  };
  Domain<2> d;
  d.size = {L, H, 1};
  d.set(Face::y_lo, FaceCondition::no_slip()).set(Face::y_hi, FaceCondition::no_slip());
  d.set(Face::x_lo, FaceCondition::velocity_inlet([&](index_t, index_t y, index_t) {
          return std::array<double, 3>{parabola(double(y)), 0, 0};
        }));
  d.set(Face::x_hi, FaceCondition::pressure(1.0));
  Fluid<D2Q9, double, TRT<D2Q9, double>, AA> f(d, TRT<D2Q9, double>(0.8));
  lbdem_test::run_to_steady(
      f, [&] { return f.velocity(L / 2, H / 2)[0]; }, 1e-10, 200000);
  double err = 0;
  for (int y = 0; y < H; ++y) err = std::max(err, std::abs(f.velocity(L / 2, y)[0] - parabola(y)));
  EXPECT_LT(err / umax, 0.01);
  double flux_in = 0, flux_out = 0;
  for (int y = 0; y < H; ++y) {
    flux_in += f.density(0, y) * f.velocity(0, y)[0];
    flux_out += f.density(L - 1, y) * f.velocity(L - 1, y)[0];
  }
  EXPECT_NEAR(flux_out / flux_in, 1.0, 1e-6);  // steady: mass in = mass out
}

template <class T, class S, class C>
double mass_drift(C c, bool walls) {
  Domain<2> d;
  d.size = {32, 32, 1};
  if (walls) {
    d.set(Face::y_lo, FaceCondition::no_slip())
        .set(Face::y_hi, FaceCondition::moving_wall({0.05, 0, 0}));
    d.solid = [](index_t x, index_t y, index_t) {
      return (x - 10) * (x - 10) + (y - 12) * (y - 12) < 16;
    };
  }
  Fluid<D2Q9, T, C, S> f(d, c);
  const double k = 2 * M_PI / 32;
  f.initialize([&](index_t x, index_t y, index_t) {
    return std::pair{1.0 + 0.01 * std::cos(k * x),
                     std::array<double, 3>{0.02 * std::sin(k * y), 0.01 * std::cos(k * x), 0}};
  });
  const double m0 = f.mass();
  f.run(10000);
  return std::abs(f.mass() - m0) / m0;
}

TEST(Conservation, ClosedBoxMassDriftOver10kSteps) {
  // Periodic box, and a box with a moving lid and a solid disk: collision and bounce-back
  // conserve mass exactly, so the drift is round-off.
  const double p_aa = mass_drift<double, AA>(BGK<D2Q9, double>(0.6), false);
  const double p_tg = mass_drift<double, TwoGrid>(TRT<D2Q9, double>(0.6), false);
  const double w_aa = mass_drift<double, AA>(MRT<D2Q9, double>(0.6), true);
  const double fl = mass_drift<float, AA>(BGK<D2Q9, float>(0.6), false);
  std::printf(
      "[mass] relative drift over 1e4 steps: periodic AA %.2e, periodic two-grid %.2e, "
      "walls+lid+disk AA %.2e; float periodic AA %.2e\n",
      p_aa, p_tg, w_aa, fl);
  EXPECT_LE(p_aa, 1e-12);
  EXPECT_LE(p_tg, 1e-12);
  EXPECT_LE(w_aa, 1e-12);
  EXPECT_LE(fl, 1e-3);  // recorded in docs/validation-lbm.md
}

// A coupling-style cell hook: in the strip x < 4 it replaces the post-collision populations by
// the equilibrium at a solid velocity u_s (a partially saturated cell with B = 1) and records
// the momentum it injected per cell, as a PSM scheme accumulates the hydrodynamic force.
struct StripHook {
  static constexpr bool active = true;
  const Grid<2>* grid = nullptr;
  std::vector<double>* injected = nullptr;  // per cell, x momentum added this step
  std::vector<int>* calls = nullptr;
  double us = 0.02;
  void operator()(const CellContext<D2Q9, double>& c) const {
    (*calls)[static_cast<std::size_t>(c.cell)] += 1;
    if (grid->coords(c.cell)[0] >= 4) return;
    const double u[2] = {us, 0.0};
    const double usq = us * us;
    double dj = 0;
    for (int i = 0; i < 9; ++i) {
      const double eq = equilibrium<D2Q9, double>(i, c.rho, u, usq);
      dj += D2Q9::c[i][0] * (eq - c.f_post[i]);
      c.f_post[i] = eq;
    }
    (*injected)[static_cast<std::size_t>(c.cell)] = dj;
  }
};

TEST(CellHook, ReplacesPostCollisionPopulationsAndConservesTheMomentumBudget) {
  Domain<2> d;
  d.size = {16, 8, 1};
  std::vector<double> injected;
  std::vector<int> calls;
  StripHook h;
  Fluid<D2Q9, double, TRT<D2Q9, double>, AA, NoForce, StripHook> f(d, TRT<D2Q9, double>(0.7), {},
                                                                   h);
  f.hook().grid = &f.grid();
  f.hook().injected = &injected;
  f.hook().calls = &calls;
  injected.assign(static_cast<std::size_t>(f.grid().padded_cells()), 0.0);
  calls.assign(injected.size(), 0);
  auto momentum = [&] {
    double j = 0;
    for (const auto& r : f.runs())
      for (index_t c = r.begin; c < r.end; ++c) {
        const auto m = f.macro(c);
        j += m.rho * m.u[0];
      }
    return j;
  };
  for (int s = 0; s < 50; ++s) {
    const double j0 = momentum();
    std::fill(injected.begin(), injected.end(), 0.0);
    f.step();
    double sum = 0;
    for (double v : injected) sum += v;
    EXPECT_NEAR(momentum() - j0, sum, 1e-14) << "step " << s;  // collision conserves the rest
  }
  for (const auto& r : f.runs())
    for (index_t c = r.begin; c < r.end; ++c) EXPECT_EQ(calls[static_cast<std::size_t>(c)], 50);
  EXPECT_GT(f.velocity(8, 4)[0], 1e-4);  // the strip drags the fluid along
}

template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(DomainInput, BadDomainsAreClearErrors) {
  EXPECT_NE(error_of([] {
              Domain<2> d;
              d.size = {8, 8, 1};
              d.set(Face::x_lo, FaceCondition::no_slip());
              Fluid<D2Q9, double, BGK<D2Q9, double>> f(d, BGK<D2Q9, double>(0.8));
            }).find("face x_lo must be periodic because its opposite face is"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              Domain<2> d;
              d.size = {0, 8, 1};
              Fluid<D2Q9, double, BGK<D2Q9, double>> f(d, BGK<D2Q9, double>(0.8));
            }).find("domain size along axis 0 is 0; it must be >= 1"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              Domain<2> d;
              d.size = {4, 4, 1};
              d.solid = [](index_t, index_t, index_t) { return true; };
              Fluid<D2Q9, double, BGK<D2Q9, double>> f(d, BGK<D2Q9, double>(0.8));
            }).find("no fluid cells"),
            std::string::npos);
}

}  // namespace
