// The paper's configuration (solver::PaperModel; MechSys, Galindo-Torres 2013) and the mode its
// limiter and its step order exist for.
//
// The MechSys solid operator gives Σ_i c_i Ω_i^s = −2 (j − ρ u_s), so a covered cell's momentum
// relative to the particle goes to (1 − 2B)(j − ρ u_s) in one update, against (1 − B) with
// Noble–Torczynski's operator (docs/guide-coupling.md). For a fully covered cell (B = 1) that is a
// reflection, −1: a period-2 mode. Lumped over a particle of mass m_s whose covered fluid has
// mass m_f (k = m_f/m_s), momentum conserved, W^n the particle's half-step velocity before step n
// and F^n = m_s (W^(n+1) − W^n) the force of step n, the solver's two solid velocities are
//   current   u_s = W^n + F^(n−1)/2m_s (the velocity-Verlet velocity at t^n, with the last load):
//             W^(n+1) + (1 + 3k) W^n − k W^(n−1) = const, a root below −1: it grows;
//   previous  u_s = ½(W^n + W^(n−1)) (MechSys's position-Verlet velocity of step n − 1):
//             W^(n+1) + (1 + k) W^n + k W^(n−1) = const, roots −1 and −k: neutral, undamped.
// Checked here exactly on one cell, then on a resolved sphere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../support/periodic_box.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"

namespace {
using namespace lbdem;
using lattice::D3Q19;
using Solid = coupling::SolidMechSys;
using NT = coupling::SolidNobleTorczynski;

/// One cell covered with weight b by a particle moving at us, updated by the PSM alone (no
/// streaming, the fluid collision's part weighted 1 − b is BGK at τ = 0.8); returns the cell's
/// momentum relative to the particle after the update, and the force on the particle.
template <class Op>
Vec<double, 3> update(double (&f)[19], double b, const Vec<double, 3>& us, Vec<double, 3>& force) {
  double rho = 0, j[3] = {};
  for (int i = 0; i < 19; ++i) {
    rho += f[i];
    for (int a = 0; a < 3; ++a) j[a] += D3Q19::c[i][a] * f[i];
  }
  double u[3], post[19], S[19] = {};
  for (int a = 0; a < 3; ++a) u[a] = j[a] / rho;
  std::copy(f, f + 19, post);
  const lbm::BGK<D3Q19, double> bgk(0.8);
  bgk.collide<false>(post, rho, u, S, bgk.omega());
  double pre[19], usa[3] = {us[0], us[1], us[2]}, fo[3];
  std::copy(f, f + 19, pre);
  double post_arr[19];
  std::copy(post, post + 19, post_arr);
  coupling::psm_single_cover<D3Q19, Op>(pre, post_arr, rho, u, 0.8, b, usa, fo);
  std::copy(post_arr, post_arr + 19, f);
  Vec<double, 3> out = Vec<double, 3>::Zero();
  double r2 = 0;
  for (int i = 0; i < 19; ++i) {
    r2 += f[i];
    for (int a = 0; a < 3; ++a) out[a] += D3Q19::c[i][a] * f[i];
  }
  force = Vec<double, 3>(fo[0], fo[1], fo[2]);
  return out - r2 * us;
}

void perturbed_cell(double (&f)[19], double ux) {
  double u[3] = {ux, -0.3 * ux, 0.5 * ux};
  const double usq = lbm::squared_speed<D3Q19, double>(u);
  for (int i = 0; i < 19; ++i)
    f[i] = lbm::equilibrium<D3Q19, double>(i, 1.0, u, usq) * (1 + 0.01 * std::sin(1.3 * i));
}

TEST(PaperCoupling, CoveredCellRelativeMomentumFollowsOneMinusTwoB) {
  for (double b : {1.0, 0.7, 0.3}) {
    double f[19], g[19];
    perturbed_cell(f, 0.02);
    std::copy(f, f + 19, g);
    const Vec<double, 3> us(0.004, 0.001, -0.002);
    Vec<double, 3> rel_f = Vec<double, 3>::Zero(), rel_g = rel_f, force;
    {  // the relative momentum before
      double rho = 0;
      for (int i = 0; i < 19; ++i) {
        rho += f[i];
        for (int a = 0; a < 3; ++a) rel_f[a] += D3Q19::c[i][a] * f[i];
      }
      rel_f -= rho * us;
      rel_g = rel_f;
    }
    for (int n = 1; n <= 6; ++n) {
      const Vec<double, 3> m = update<Solid>(f, b, us, force);
      const Vec<double, 3> nt = update<NT>(g, b, us, force);
      // MechSys: (1 − 2B)^n, a sign flip every update at B = 1; Noble–Torczynski: (1 − B)^n.
      EXPECT_NEAR((m - std::pow(1 - 2 * b, n) * rel_f).norm(), 0, 1e-15) << "B " << b << " n " << n;
      EXPECT_NEAR((nt - std::pow(1 - b, n) * rel_g).norm(), 0, 1e-15) << "B " << b << " n " << n;
    }
  }
}

/// The lumped particle: a fully covered cell of fluid mass m_f = ρ carried by a free particle of
/// mass m_s = m_f / k, coupled each step through the MechSys operator (B = 1), its half-step
/// velocity W kicked by the force (leapfrog); u_s as the solver forms it. Returns W after each
/// step.
std::vector<double> lumped_velocities(double k, bool previous, int steps) {
  double f[19];
  perturbed_cell(f, 0.01);
  double rho = 0;
  for (double v : f) rho += v;
  const double ms = rho / k;
  Vec<double, 3> W = Vec<double, 3>::Zero(), Wprev = W, Fprev = W, force;
  std::vector<double> wx{0.0};
  for (int n = 0; n < steps; ++n) {
    const Vec<double, 3> us =
        previous ? Vec<double, 3>(0.5 * (W + Wprev)) : Vec<double, 3>(W + 0.5 * Fprev / ms);
    update<Solid>(f, 1.0, us, force);
    Wprev = W, Fprev = force;
    W += force / ms;
    wx.push_back(W[0]);
  }
  return wx;
}

TEST(PaperCoupling, LumpedParticleGrowsWithCurrentAndIsNeutralWithPreviousSolidVelocity) {
  for (double ratio : {1.5, 2.5, 8.0}) {
    const double k = 1 / ratio;
    // the increments d^n = W^n − W^(n−1) obey the homogeneous recurrence
    const auto c = lumped_velocities(k, false, 16), p = lumped_velocities(k, true, 16);
    for (std::size_t n = 3; n + 1 < c.size(); ++n) {
      const double c2 = c[n + 1] - c[n], c1 = c[n] - c[n - 1], c0 = c[n - 1] - c[n - 2];
      EXPECT_NEAR(c2 + (1 + 3 * k) * c1 - k * c0, 0.0, 1e-9 * std::abs(c1)) << "ratio " << ratio;
      const double p2 = p[n + 1] - p[n], p1 = p[n] - p[n - 1], p0 = p[n - 1] - p[n - 2];
      EXPECT_NEAR(p2 + (1 + k) * p1 + k * p0, 0.0, 1e-9 * std::abs(p1)) << "ratio " << ratio;
    }
    // current: the root −((1 + 3k) + sqrt((1 + 3k)² + 4k))/2 lies below −1 for every k > 0
    const double grow = ((1 + 3 * k) + std::sqrt((1 + 3 * k) * (1 + 3 * k) + 4 * k)) / 2;
    EXPECT_GT(grow, 1.0);
    const double amp = std::abs(c[15] - c[14]) / std::abs(c[11] - c[10]);
    EXPECT_NEAR(std::pow(amp, 0.25), grow, 0.02 * grow) << "ratio " << ratio;
    // previous: roots −1 and −k, so after the −k part has died the increments alternate at a
    // constant amplitude
    EXPECT_NEAR(std::abs(p[15] - p[14]) / std::abs(p[14] - p[13]), 1.0, std::pow(k, 13) * 4)
        << "ratio " << ratio;
  }
}

// --- a resolved sphere --------------------------------------------------------------------------

/// The paper's model, or it with one slot changed.
using Paper = solver::PaperModel<double, D3Q19>;
struct PaperNoLimiter : Paper {
  using limiter = lbm::NoLimiter;
};
struct PaperCurrentUs : Paper {
  using step_order = solver::StepOrder<solver::SolidVelocity::current, solver::DemSubsteps::one,
                                       solver::HydroKick::full_step>;
};
struct PaperCurrentUsNoLimiter : PaperCurrentUs {
  using limiter = lbm::NoLimiter;
};
struct PaperNT : Paper {  // the paper's coverage and weighting with Noble–Torczynski's operator
  using coupling =
      lbdem::coupling::Psm<lbdem::coupling::EdgeLength, lbdem::coupling::WeightTau, NT, true>;
};

constexpr int kBox = 24;
constexpr double kRadius = 4.5;  // cells
constexpr double kTau = 0.8;

/// A sphere of radius 4.5 cells at the centre of a periodic 24³ box of fluid at rest, then set
/// moving impulsively at u0 (lattice units) along x. SI scales: Δx = 1 mm, ν = 1e-6, ρ_f = 1000.
template <class M>
struct Sphere {
  solver::Solver<M> s;
  explicit Sphere(double density_ratio, bool fixed, double u0, bool allow_unstable = false)
      : s(box(), fluid_domain(), units(), M::make_collision(kTau, 0.0)) {
    s.settings.allow_unstable_coupling = allow_unstable;
    dem::Material<double> m;
    m.density = 1000 * density_ratio;
    m.stiffness = 1e-3;  // soft: one DEM step of the fluid's Δt = 0.1 s is stable
    m.restitution = 0.5;
    const int mat = s.dem().add_material(m);
    const double c = kBox * 1e-3 / 2;
    s.dem().add_particle(Vec<double, 3>(c, c, c), Vec<double, 3>::Zero(), kRadius * 1e-3, mat);
    if (fixed) s.dem().particles.fix(0);
    s.fluid().initialize(1.0, {u0, 0, 0});
    s.initialize();
  }
  static dem::Domain<double, 3> box() { return lbdem_test::periodic_dem_box(kBox, 1e-3); }
  static lbm::Domain<3> fluid_domain() { return lbdem_test::periodic_fluid_domain(kBox); }
  static solver::FluidUnits units() {
    const double dx = 1e-3, nu = 1e-6;
    return {dx, (kTau - 0.5) / 3 * dx * dx / nu, 1000};
  }
  /// Cells fully inside the sphere (all 8 corners: edge-length coverage 1).
  std::vector<index_t> interior() {
    std::vector<index_t> cells;
    const double c = kBox / 2.0 - 0.5;  // the centre in lattice coordinates (cell centres at ints)
    const auto& g = s.fluid().grid();
    for (index_t z = 0; z < kBox; ++z)
      for (index_t y = 0; y < kBox; ++y)
        for (index_t x = 0; x < kBox; ++x) {
          const double d = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
          if (d + std::sqrt(3.0) / 2 < kRadius) cells.push_back(g.cell(x, y, z));
        }
    return cells;
  }
  /// Σ over the interior cells of j_x − ρ u_s,x (lattice units; u_s = the particle's velocity).
  double relative_momentum(const std::vector<index_t>& cells) {
    const double vs = s.dem().particles.v[0][0] * s.units().dt / s.units().dx;
    double m = 0;
    for (index_t c : cells) {
      double f[19];
      s.fluid().populations(c, f);
      double rho = 0, jx = 0;
      for (int i = 0; i < 19; ++i) rho += f[i], jx += D3Q19::c[i][0] * f[i];
      m += jx - rho * vs;
    }
    return m;
  }
  double min_population() {
    double fmin = 1;
    for (const auto& r : s.fluid().runs())
      for (index_t c = r.begin; c < r.end; ++c) {
        double f[19];
        s.fluid().populations(c, f);
        for (double v : f) fmin = std::min(fmin, v);
      }
    return fmin;
  }
};

/// The share of interior cells with a neighbour outside the interior: what streaming can exchange
/// with the surface per step, at most (the rest stream among interior cells).
template <class M>
double surface_share(Sphere<M>& sp, const std::vector<index_t>& cells) {
  const auto& g = sp.s.fluid().grid();
  std::vector<char> in(std::size_t(g.padded_cells()), 0);
  for (index_t c : cells) in[std::size_t(c)] = 1;
  int edge = 0;
  for (index_t c : cells) {
    const auto p = g.coords(c);
    for (int i = 1; i < 19; ++i) {
      const index_t n = g.cell(p[0] + D3Q19::c[i][0], p[1] + D3Q19::c[i][1], p[2] + D3Q19::c[i][2]);
      if (!in[std::size_t(n)]) {
        ++edge;
        break;
      }
    }
  }
  return double(edge) / double(cells.size());
}

TEST(PaperCoupling, SphereAtRestReflectsItsInteriorMomentumEveryStep) {
  // Fixed sphere, no limiter (allowed: nothing moves): the interior's relative momentum flips
  // sign every step with an amplitude kept but for what streams across the interior's edge.
  Sphere<PaperNoLimiter> sp(2.5, /*fixed=*/true, 0.01);
  const auto cells = sp.interior();
  ASSERT_GT(cells.size(), 150U);
  const double leak = surface_share(sp, cells);
  double m = sp.relative_momentum(cells);
  const double m0 = m;
  for (int n = 1; n <= 12; ++n) {
    sp.s.step();
    const double next = sp.relative_momentum(cells);
    EXPECT_LT(next * m, 0.0) << "step " << n << ": the sign must flip";
    EXPECT_GT(std::abs(next), (1 - leak) * std::abs(m)) << "step " << n;
    m = next;
  }
  EXPECT_GT(std::abs(m), 0.3 * std::abs(m0));  // period 2, still there after 12 steps
}

TEST(PaperCoupling, SphereAtRestWithNobleTorczynskiLosesItsInteriorMomentum) {
  // B = 1 in the interior: (1 − B) = 0, all that is left after a step streamed in from the edge.
  Sphere<PaperNT> sp(2.5, /*fixed=*/true, 0.01);
  const auto cells = sp.interior();
  const double leak = surface_share(sp, cells);
  const double m0 = sp.relative_momentum(cells);
  for (int n = 1; n <= 12; ++n) {
    sp.s.step();
    EXPECT_LT(std::abs(sp.relative_momentum(cells)), leak * std::abs(m0)) << "step " << n;
  }
}

TEST(PaperCoupling, CurrentSolidVelocityDivergesEvenWithTheLimiter) {
  // Refused by default; run anyway, the free sphere's mode grows until the monitor stops the run
  // (the lumped root below −1): the limiter keeps populations non-negative, but the particle's
  // force is the unscaled B Ω^s.
  EXPECT_THROW(Sphere<PaperCurrentUs>(2.5, false, 0.01), InputError);
  Sphere<PaperCurrentUs> sp(2.5, /*fixed=*/false, 0.01, /*allow_unstable=*/true);
  EXPECT_THROW(
      {
        for (int n = 0; n < 2000; ++n) sp.s.step();
      },
      StabilityError);
}

TEST(PaperCoupling, PaperModelBoundsTheFreeSpheresModeAndCarriesItToTheCommonVelocity) {
  // The whole configuration (limiter, previous u_s, one DEM step, full-step kick): the interior's
  // relative momentum oscillates at period 2, never above its amplitude after the first step
  // (the impulsive start), and dies out (the partly covered surface cells damp what the lumped
  // model leaves neutral); the sphere ends at the common velocity of momentum conservation,
  // u0 N / (N + m_s), N the box's cells (the PSM's fluid fills the sphere's cells too, ρ_f = 1).
  Sphere<Paper> sp(2.5, /*fixed=*/false, 0.01);
  const auto cells = sp.interior();
  double early = 0, late = 0, m400 = 0;
  for (int n = 1; n <= 2000; ++n) {
    sp.s.step();
    const double m = std::abs(sp.relative_momentum(cells));
    if (n <= 20) early = std::max(early, m);
    if (n > 20 && n <= 400) late = std::max(late, m);
    if (n == 400) m400 = m;
  }
  EXPECT_LE(late, early) << "the period-2 mode must not grow after the start";
  EXPECT_LT(m400, 0.1 * early) << "and must die out";
  const double vs = sp.s.dem().particles.v[0][0] * sp.s.units().dt / 1e-3;
  const double vol = 4.0 / 3 * std::numbers::pi * std::pow(kRadius, 3), n = kBox * kBox * kBox;
  const double common = 0.01 * n / (n + 2.5 * vol);
  EXPECT_NEAR(vs, common, 0.03 * common);
  EXPECT_EQ(sp.s.limiter_total().cells, 0.0);  // a small perturbation never needs limiting
}

TEST(PaperCoupling, ParticleForceIsTheUnscaledSolidTermWhereTheLimiterActs) {
  // A fixed sphere spun fast enough (surface speed 0.3 lattice) that the MechSys update drives
  // populations negative near its surface: with the limiter they stay non-negative, and the
  // torque on the sphere is that of the unlimited update (MechSys takes the force from B Ω^s).
  Sphere<Paper> lim(2.5, /*fixed=*/true, 0.0);
  Sphere<PaperNoLimiter> raw(2.5, /*fixed=*/true, 0.0);
  const double w = 0.3 / kRadius / lim.s.units().dt;  // rad/s
  for (auto* P : {&lim.s.dem().particles, &raw.s.dem().particles}) P->w[2][0] = w;
  lim.s.step(), raw.s.step();
  EXPECT_GT(lim.s.limiter_last().cells, 0.0);
  EXPECT_GE(lim.min_population(), 0.0);
  EXPECT_LT(raw.min_population(), 0.0);
  const double tl = lim.s.dem().particles.t_ext[2][0], tr = raw.s.dem().particles.t_ext[2][0];
  EXPECT_NE(tl, 0.0);
  EXPECT_DOUBLE_EQ(tl, tr);
}

template <class M>
std::string refusal(double density_ratio, bool fixed) {
  try {
    Sphere<M> sp(density_ratio, fixed, 0.0);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PaperCoupling, MechSysOperatorWithTheCurrentSolidVelocityIsRefusedForMovingParticles) {
  const std::string want = "needs the solid velocity of the previous step";
  EXPECT_NE(refusal<PaperCurrentUsNoLimiter>(8.0, false).find(want), std::string::npos);
  EXPECT_NE(refusal<PaperCurrentUs>(8.0, false).find(want), std::string::npos);
  EXPECT_EQ(refusal<PaperCurrentUs>(2.5, true), "");   // nothing moves
  EXPECT_EQ(refusal<PaperNoLimiter>(1.5, false), "");  // previous u_s: neutral, allowed
}

}  // namespace
