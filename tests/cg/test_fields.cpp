// CG fields on configurations with known answers (docs/design.md §7, §9): lattices (φ for
// every kernel), homogeneous shear (γ̇, T = 0), fluctuations of known variance (T, kinetic
// stress), contact stress of two particles, a packing at rest under gravity (momentum balance and
// P = weight above), conservation of mass and momentum, SI vs cgs invariance, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "cg_test_util.hpp"
#include "lbdem/cg.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using namespace lbdem::cg;
using cgtest::Contacts;
using cgtest::Particles;
using lbdem::index_t;
constexpr double pi = std::numbers::pi;

/// Simple cubic lattice of spacing a at (i + ½) a for i in [lo, hi), radius r, mass m.
Particles<3> cubic_lattice(int lo, int hi, double a, double r, double m) {
  Particles<3> p;
  for (int k = lo; k < hi; ++k)
    for (int j = lo; j < hi; ++j)
      for (int i = lo; i < hi; ++i)
        p.add({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, {0, 0, 0}, r, m);
  return p;
}

template <class Coords, class Kernel, class Fields = StandardFields>
FieldTable run(const Particles<3>& p, const Contacts<3>& c, Point<3> lo, Point<3> hi, double cell,
               Kernel k, typename Fields::Params params = {}, unsigned periodic = 0) {
  CoarseGrain<double, 3, Coords, Kernel, Fields> cg(lo, hi, cell, k, params);
  cg.set_periodic(periodic);
  return cg.compute(p.view(), c.view());
}

// --- φ on a lattice ---------------------------------------------------------------------------

// The domain [0.3, 8.3]³ with cells of two lattice spacings: every face cuts particles, yet each
// cell holds exactly 8 lattice periods, so φ = φ0 = (4/3)π r³/a³ exactly for the box (exact
// volume or centres). The smooth kernels see an (effectively infinite) lattice: Σ_p ψ(x - x_p)
// equals 1/a³ up to the aliasing error of the kernel's Fourier transform at the reciprocal
// lattice vectors; the tolerances are 3x the measured values, far below a wrong normalization.
TEST(LatticeVolumeFraction, KnownForEveryKernelIncludingCutParticles3D) {
  const double a = 1, r = 0.4, phi0 = 4.0 / 3.0 * pi * r * r * r;
  const auto p = cubic_lattice(-5, 14, a, r, 1.0);
  const Contacts<3> none;
  const Point<3> lo{0.3, 0.3, 0.3}, hi{8.3, 8.3, 8.3};
  struct Case {
    const char* name;
    FieldTable t;
    double tol;
  };
  Case cases[] = {
      {"box exact", run<XYZ>(p, none, lo, hi, 2.0, Box{}), 1e-12},
      {"box centre", run<XYZ>(p, none, lo, hi, 2.0, Box{0, Box::Volume::centre}), 1e-12},
      {"box exact, stencil 1", run<XYZ>(p, none, lo, hi, 2.0, Box{1}), 1e-12},
      {"lucy c=3a", run<XYZ>(p, none, lo, hi, 1.0, Lucy(3.0)), 1e-3},
      {"gauss w=a", run<XYZ>(p, none, lo, hi, 1.0, Gauss(1.0, 3.0)), 3e-3},
      {"gauss w=a cut 5", run<XYZ>(p, none, lo, hi, 1.0, Gauss(1.0, 5.0)), 3e-6},
  };
  for (const Case& c : cases) {
    double worst = 0;
    for (index_t i = 0; i < c.t.n; ++i) worst = std::max(worst, std::abs(c.t("phi", i) / phi0 - 1));
    EXPECT_LT(worst, c.tol) << c.name;
    std::printf("  lattice phi, %-22s max |phi/phi0 - 1| = %.2e\n", c.name, worst);
  }
}

TEST(LatticeVolumeFraction, ExactBoxInXZAndIn2D) {
  const double a = 1, r = 0.45;
  const auto p = cubic_lattice(-2, 10, a, r, 1.0);
  const Contacts<3> none;
  // XZ: y averaged over [0, 6] (whole lattice periods), x and z cut by 1.5a cells at offset 0.3:
  // each cell column holds 1.5 periods in x and z, so use 3a cells to stay exact.
  const auto t = run<XZ>(p, none, {0.3, 0.0, 0.3}, {6.3, 6.0, 6.3}, 3.0, Box{});
  for (index_t i = 0; i < t.n; ++i) EXPECT_NEAR(t("phi", i), 4.0 / 3.0 * pi * r * r * r, 1e-12);
  // 2D disks on a square lattice, exact areas.
  Particles<2> d;
  for (int j = -2; j < 10; ++j)
    for (int i = -2; i < 10; ++i) d.add({i + 0.5, j + 0.5}, {0, 0}, r, 1.0);
  CoarseGrain<double, 2, XY2, Box> cg({0.3, 0.3}, {6.3, 6.3}, 2.0);
  const auto t2 = cg.compute(d.view());
  for (index_t i = 0; i < t2.n; ++i) EXPECT_NEAR(t2("phi", i), pi * r * r, 1e-14);
  // Smooth kernels in 2D (aliasing tolerance as in 3D: 3x the measured residue), on a lattice
  // reaching beyond the cut-off around the domain.
  Particles<2> wide;
  for (int j = -7; j < 14; ++j)
    for (int i = -7; i < 14; ++i) wide.add({i + 0.5, j + 0.5}, {0, 0}, r, 1.0);
  CoarseGrain<double, 2, XY2, Gauss> cgg({0.3, 0.3}, {6.3, 6.3}, 0.5, Gauss(1.0, 5.0));
  CoarseGrain<double, 2, XY2, Lucy> cgl({0.3, 0.3}, {6.3, 6.3}, 0.5, Lucy(3.0));
  const auto tg = cgg.compute(wide.view()), tl = cgl.compute(wide.view());
  double wg = 0, wl = 0;
  for (index_t i = 0; i < tg.n; ++i) {
    wg = std::max(wg, std::abs(tg("phi", i) / (pi * r * r) - 1));
    wl = std::max(wl, std::abs(tl("phi", i) / (pi * r * r) - 1));
  }
  std::printf("  2D lattice phi: gauss w=a cut 5 %.2e, lucy c=3a %.2e\n", wg, wl);
  EXPECT_LT(wg, 1e-5);  // measured 2.9e-6
  EXPECT_LT(wl, 8e-3);  // measured 2.7e-3
}

// --- homogeneous simple shear --------------------------------------------------------------------

Particles<3> sheared_lattice(double gd, double sigma, unsigned seed) {
  auto p = cubic_lattice(-3, 13, 1.0, 0.45, 2.0);
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0, 1);
  for (index_t k = 0; k < p.size(); ++k) {
    p.v[0][k] = gd * p.x[2][k] + sigma * noise(gen);
    p.v[1][k] = sigma * noise(gen);
    p.v[2][k] = sigma * noise(gen);
  }
  return p;
}

TEST(SimpleShear, GivesTheImposedStrainRateAndZeroTemperature) {
  const double gd = 0.7;
  const auto p = sheared_lattice(gd, 0.0, 1);
  const Contacts<3> none;
  const Point<3> lo{0.3, 0.3, 0.3}, hi{10.3, 10.3, 10.3};
  const double vmax = gd * 13;
  for (const auto& [name, t] :
       {std::pair{"box exact", run<XYZ>(p, none, lo, hi, 2.0, Box{})},
        std::pair{"box centre", run<XYZ>(p, none, lo, hi, 2.0, Box{0, Box::Volume::centre})},
        std::pair{"lucy", run<XYZ>(p, none, lo, hi, 1.0, Lucy(3.0))},
        std::pair{"xz box", run<XZ>(p, none, {0.3, 0.0, 0.3}, {10.3, 10.0, 10.3}, 2.0, Box{})}}) {
    for (index_t i = 0; i < t.n; ++i) {
      ASSERT_TRUE(t.defined("gamma_dot", i)) << name;
      EXPECT_NEAR(t("gamma_dot", i), gd, 1e-12 * gd) << name << " rve " << i;
      EXPECT_NEAR(t("gradv_zx", i), gd, 1e-12 * gd) << name;  // ∂_z v_x
      // rounding of the moment sums: ~1e-16 of the largest v² = (γ̇ z_max)²
      EXPECT_NEAR(t("T", i), 0.0, 1e-14 * vmax * vmax) << name;
      EXPECT_NEAR(t("sk_xx", i), 0.0, 1e-12) << name;
      EXPECT_NEAR(t("sk_xz", i), 0.0, 1e-12) << name;
    }
  }
  // Without removing the mean shear, an RVE of height 2a holding layers z_c ± ½a reports the
  // mean-flow variance as temperature: T = γ̇² (a/2)² / 3 (centre binning: two layers).
  const auto raw =
      run<XYZ>(p, none, lo, hi, 2.0, Box{0, Box::Volume::centre}, StandardFields::Params{false});
  for (index_t i = 0; i < raw.n; ++i) EXPECT_NEAR(raw("T", i), gd * gd * 0.25 / 3, 1e-12);
}

TEST(SimpleShear, FluctuationsOfKnownVarianceGiveTAndKineticStress) {
  // Zero mean flow, one bulk RVE over N = 4096 particles, the mean and the three slopes of the
  // linear mean flow fitted (the bulk axes are not periodic): the unbiased expectations are
  // T = s² (1 - 4/N) and σk_xx = ρ s² (1 - 4/N); sampling error of the variance is s² √(2/(3N))
  // for T (three components) and s² √(2/N) for one stress component: tolerance 4 sigma.
  const double s = 0.3;
  auto p = cubic_lattice(0, 16, 1.0, 0.45, 2.0);
  std::mt19937 gen(4);
  std::normal_distribution<double> noise(0, s);
  for (index_t k = 0; k < p.size(); ++k)
    for (int a = 0; a < 3; ++a) p.v[a][k] = noise(gen);
  const Contacts<3> none;
  const auto t = run<Bulk>(p, none, {0, 0, 0}, {16, 16, 16}, 1.0, Box{});
  const double N = static_cast<double>(p.size()), rho = 2.0 * N / (16.0 * 16 * 16);
  EXPECT_NEAR(t("T", 0), s * s * (1 - 4 / N), 4 * s * s * std::sqrt(2 / (3 * N)));
  EXPECT_NEAR(t("sk_xx", 0), rho * s * s * (1 - 4 / N), 4 * rho * s * s * std::sqrt(2 / N));
  EXPECT_NEAR(t("sk_xy", 0), 0.0, 4 * rho * s * s / std::sqrt(N));
  EXPECT_DOUBLE_EQ(t("sk_xy", 0), t("sk_yx", 0));
  // Shear plus noise, resolved in 2a cells: everything is linear in v, so with the mean shear
  // removed each RVE must report exactly the T and σk of the noise alone (same realization).
  const auto q = sheared_lattice(0.7, s, 8), q0 = sheared_lattice(0.0, s, 8);
  const auto ts = run<XYZ>(q, none, {0.3, 0.3, 0.3}, {10.3, 10.3, 10.3}, 2.0, Box{});
  const auto t0 = run<XYZ>(q0, none, {0.3, 0.3, 0.3}, {10.3, 10.3, 10.3}, 2.0, Box{});
  double mean_T = 0;
  for (index_t i = 0; i < ts.n; ++i) {
    EXPECT_NEAR(ts("T", i), t0("T", i), 1e-10 * s * s) << i;
    EXPECT_NEAR(ts("sk_xz", i), t0("sk_xz", i), 1e-10 * s * s) << i;
    mean_T += ts("T", i) / ts.n;
  }
  // About s²: ~15 particles' worth per RVE, minus the RVE mean and the local gradient (~7 %).
  EXPECT_NEAR(mean_T, 0.93 * s * s, 0.04 * s * s);
}

// --- contact stress -----------------------------------------------------------------------------

TEST(ContactStress, TwoParticlesGiveForceTimesBranchOverVolume) {
  Particles<3> p;
  p.add({1, 1, 1}, {0, 0, 0}, 0.5, 1);
  p.add({2, 1, 1}, {0, 0, 0}, 0.5, 1);
  Contacts<3> c;
  const double F = 3.0, Ft = 0.5;
  c.add(0, 1, {1.5, 1, 1}, {-F, 0, Ft});  // on particle 0: pushed left, sheared along z
  // One RVE (bulk over [0,3]³): σ = f ⊗ (x_0 - x_1) / V, x_0 - x_1 = (-1, 0, 0).
  const auto t = run<Bulk>(p, c, {0, 0, 0}, {3, 3, 3}, 1.0, Box{});
  EXPECT_NEAR(t("sc_xx", 0), F / 27, 1e-15);
  EXPECT_NEAR(t("sc_zx", 0), -Ft / 27, 1e-15);
  EXPECT_NEAR(t("sc_xz", 0), 0.0, 1e-15);
  EXPECT_NEAR(t("sc_yy", 0), 0.0, 1e-15);
  // Cells of 1.2 along x: the branch line [1, 2] lies 0.2 in cell 0 and 0.8 in cell 1.
  const auto s = run<X>(p, c, {0, 0, 0}, {3.6, 3, 3}, 1.2, Box{});
  const double v = 1.2 * 9;
  EXPECT_NEAR(s("sc_xx", 0), F * 0.2 / v, 1e-14);
  EXPECT_NEAR(s("sc_xx", 1), F * 0.8 / v, 1e-14);
  EXPECT_NEAR(s("sc_xx", 2), 0.0, 1e-15);
  // Smooth kernel: the line integral integrates to f ⊗ l over space.
  // (The grid sum of the truncated Gaussian misses ~1e-6: its jump e^-8 at the cut-off.)
  const auto g = run<X>(p, c, {-6, 0, 0}, {9, 3, 3}, 0.1, Gauss(0.5, 4.0));
  double integral = 0;
  for (index_t i = 0; i < g.n; ++i) integral += g("sc_xx", i) * 0.1 * 9;
  EXPECT_NEAR(integral, F, 1e-5 * F);
}

TEST(ContactStress, WallContactUsesTheBranchToTheContactPoint) {
  Particles<3> p;
  p.add({1, 1, 0.5}, {0, 0, 0}, 0.5, 1);
  Contacts<3> c;
  c.add(0, -1, {1, 1, 0}, {0, 0, 2.0});  // floor pushes up
  const auto t = run<Bulk>(p, c, {0, 0, 0}, {2, 2, 2}, 1.0, Box{});
  EXPECT_NEAR(t("sc_zz", 0), 2.0 * 0.5 / 8, 1e-15);
}

// --- a packing at rest under gravity -------------------------------------------------------------

using cgtest::Column;

TEST(StaticPacking, PressureEqualsTheWeightAboveAndMomentumBalances) {
  const Column col;
  using F = RheologyFields;
  const double top = col.nz;
  // Slabs of one layer, aligned: σ_zz = σ_xx = P = weight above the slab centre, exactly.
  const auto t = run<Z, Box, F>(col.p, col.c, {0, 0, 0}, {3, 3, top}, 1.0, Box{}, {}, 0b011);
  for (index_t k = 0; k < t.n; ++k) {
    const double w = col.weight_above(k + 0.5);
    EXPECT_NEAR(t("sc_zz", k), w, 1e-12 * w) << k;
    EXPECT_NEAR(t("sc_xx", k), w, 1e-12 * w) << k;
    EXPECT_NEAR(t("P", k), w, 1e-12 * w) << k;
    EXPECT_NEAR(t("tau", k), 0.0, 1e-12 * w) << k;
  }
  // ∂_z σ_zz = -ρ_s φ g (compressive-positive stress; ∇·σ + ρ_s φ g = 0 with tension positive),
  // central differences over the interior slabs.
  const double rho_s = col.m / (4.0 / 3.0 * pi * col.r * col.r * col.r);
  for (index_t k = 1; k + 1 < t.n; ++k) {
    const double div = (t("sc_zz", k + 1) - t("sc_zz", k - 1)) / 2.0;
    const double body = rho_s * t("phi", k) * col.g;
    EXPECT_NEAR(div + body, 0.0, 1e-12 * body) << k;
  }
  // Slabs of 1.5 d cut spheres: each slab face misplaces at most (3/16) r of one sphere's weight
  // per column, so |σ_zz - slab-mean weight| <= (3/8) r m g / (d² h).
  const auto u = run<Z, Box, F>(col.p, col.c, {0, 0, 0}, {3, 3, top}, 1.5, Box{}, {}, 0b011);
  const double bound = 3.0 / 8 * col.r * col.m * col.g / 1.5;
  double worst = 0;
  for (index_t k = 0; k < u.n; ++k) {
    const double w = col.slab_weight(1.5 * k, 1.5 * (k + 1));
    worst = std::max(worst, std::abs(u("sc_zz", k) - w));
    EXPECT_LE(std::abs(u("sc_zz", k) - w), bound) << k;
  }
  EXPECT_GT(worst, 0.01 * bound);  // the bound is not vacuous: cut spheres do show
  // Smooth kernel (Gauss w = d, cut 4): the CG identity ∂_z σ_zz = -ρ g holds pointwise; central
  // differences on a 0.1 d grid leave O(h²) ~ 1e-3 relative in the interior (3 w from the ends).
  const auto s =
      run<Z, Gauss, F>(col.p, col.c, {0, 0, 0}, {3, 3, top}, 0.1, Gauss(1.0, 4.0), {}, 0b011);
  double worst_rel = 0;
  for (index_t k = 1; k + 1 < s.n; ++k) {
    const double z = 0.1 * (k + 0.5);
    if (z < 4 || z > top - 4) continue;
    const double div = (s("sc_zz", k + 1) - s("sc_zz", k - 1)) / 0.2;
    const double body = s("rho", k) * col.g;
    worst_rel = std::max(worst_rel, std::abs(div + body) / body);
    // The exact weight above ripples by ~0.1 m g around the linear m g (n_z - z)/d² between
    // sphere centres and contact planes; the smooth kernel averages the ripple out.
    const double linear = col.m * col.g * (col.nz - z);
    EXPECT_NEAR(s("P", k), linear, 1e-3 * linear) << z;
  }
  EXPECT_LT(worst_rel, 2e-3);
  std::printf("  static column, gauss w=d: max |dsigma/dz + rho g|/(rho g) = %.2e\n", worst_rel);
}

// --- conservation -------------------------------------------------------------------------------

TEST(CgConservation, IntegralsOfMassAndMomentumEqualParticleTotals) {
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> u(0.5, 9.5), v(-1, 1), rr(0.2, 0.5);
  Particles<3> p;
  double M = 0, P[3] = {0, 0, 0}, V = 0;
  for (int k = 0; k < 3000; ++k) {
    const double r = rr(gen), m = 2.5 * 4.0 / 3.0 * pi * r * r * r;
    p.add({u(gen), u(gen), u(gen)}, {v(gen), v(gen), v(gen)}, r, m);
    M += m;
    V += 4.0 / 3.0 * pi * r * r * r;
    for (int a = 0; a < 3; ++a) P[a] += m * p.v[a].back();
  }
  const Contacts<3> none;
  const auto check = [&](const FieldTable& t, double cellv, double tol, const char* name) {
    double m = 0, vol = 0, mom[3] = {0, 0, 0};
    for (index_t i = 0; i < t.n; ++i) {
      m += t("rho", i) * cellv;
      vol += t("phi", i) * cellv;
      for (int a = 0; a < 3; ++a) mom[a] += t("rho", i) * t(std::string("v") + "xyz"[a], i) * cellv;
    }
    EXPECT_NEAR(m / M, 1.0, tol) << name;
    EXPECT_NEAR(vol / V, 1.0, tol) << name;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(mom[a], P[a], tol * M) << name;
  };
  check(run<XYZ>(p, none, {0, 0, 0}, {10, 10, 10}, 0.7, Box{}), std::pow(10.0 / 14, 3), 1e-12,
        "box exact");  // 0.7 -> 14 cells of 10/14
  check(run<XYZ>(p, none, {0, 0, 0}, {10, 10, 10}, 1.0, Box{1}, {}, 0b111), 1.0, 1e-12,
        "box stencil 1, periodic");
  // Periodic domain: every image counted, the kernel sum over grid nodes is 1 up to aliasing.
  check(run<XYZ>(p, none, {0, 0, 0}, {10, 10, 10}, 0.5, Lucy(2.0), {}, 0b111), 0.125, 1e-4,
        "lucy periodic");
}

// --- units --------------------------------------------------------------------------------------

TEST(DimensionalConsistency, SIAndCgsGiveTheSameDimensionlessNumbers) {
  // The static column, sheared (v_x = γ̇ z) with fluctuations, in water-like viscosity. SI:
  // m, kg, s; cgs: cm = 100 m, g = 1000 kg: positions and velocities x100, masses x1000, forces
  // (dyn) x1e5, viscosity (P = g/(cm s)) x10.
  const Column col;
  auto si = col.p;
  std::mt19937 gen(21);
  std::normal_distribution<double> noise(0, 0.002);
  const double L = 3e-3, M = 1e-5;  // sphere diameter 3 mm, mass 1e-5 kg
  for (index_t k = 0; k < si.size(); ++k) {
    for (int a = 0; a < 3; ++a) si.x[a][k] *= L;
    si.r[static_cast<std::size_t>(k)] *= L;
    si.m[static_cast<std::size_t>(k)] = M;
    si.v[0][k] = 5.0 * si.x[2][k] + noise(gen);
    si.v[1][k] = noise(gen);
    si.v[2][k] = noise(gen);
  }
  auto sic = col.c;
  for (std::size_t k = 0; k < sic.i.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      sic.c[a][k] *= L;
      sic.bi[a][k] *= L;
      sic.bj[a][k] *= L;
      sic.f[a][k] *= M / col.m * 1e-3;  // some force scale
    }
  auto cgs = si;
  auto cgsc = sic;
  for (index_t k = 0; k < cgs.size(); ++k) {
    for (int a = 0; a < 3; ++a) cgs.x[a][k] *= 100, cgs.v[a][k] *= 100;
    cgs.r[static_cast<std::size_t>(k)] *= 100;
    cgs.m[static_cast<std::size_t>(k)] *= 1000;
  }
  for (std::size_t k = 0; k < cgsc.i.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      cgsc.c[a][k] *= 100;
      cgsc.bi[a][k] *= 100;
      cgsc.bj[a][k] *= 100;
      cgsc.f[a][k] *= 1e5;
    }
  RheologyParams psi{.eta_f = 1e-3}, pcgs{.eta_f = 1e-2};
  const double H = col.nz * L;
  const auto a =
      run<Z, Box, RheologyFields>(si, sic, {0, 0, 0}, {3 * L, 3 * L, H}, 2 * L, Box{}, psi, 0b011);
  const auto b = run<Z, Box, RheologyFields>(cgs, cgsc, {0, 0, 0}, {300 * L, 300 * L, 100 * H},
                                             200 * L, Box{}, pcgs, 0b011);
  ASSERT_EQ(a.n, b.n);
  for (const char* f : {"I", "J", "St", "lambda", "G", "mu", "Theta", "phi", "Zc", "state"})
    for (index_t i = 0; i < a.n; ++i) {
      ASSERT_EQ(a.defined(f, i), b.defined(f, i)) << f;
      EXPECT_NEAR(a(f, i), b(f, i), 1e-11 * std::abs(a(f, i)) + 1e-300) << f << " rve " << i;
    }
  EXPECT_GT(a("G", 2), 0.0);
  EXPECT_GT(a("Theta", 2), 0.0);
}

// --- undefined values and bad input -------------------------------------------------------------

TEST(Undefined, EmptyRvesAndZeroPressureAreFlaggedNotNaN) {
  Particles<3> p;
  p.add({0.5, 0.5, 0.5}, {1, 0, 0}, 0.4, 1);  // one particle, no contacts, cell 0 only
  const Contacts<3> none;
  const auto t =
      run<X, Box, RheologyFields>(p, none, {0, 0, 0}, {3, 1, 1}, 1.0, Box{}, {.eta_f = 1e-3});
  EXPECT_TRUE(t.defined("phi", 1));  // φ = 0 is a value, not undefined
  EXPECT_FALSE(t.defined("vx", 1));
  EXPECT_TRUE(t.flags[1] & empty);
  EXPECT_FALSE(t.defined("mu", 0));  // P = 0
  EXPECT_TRUE(t.flags[0] & no_pressure);
  EXPECT_FALSE(t.defined("gamma_dot", 0));  // no occupied neighbour
  for (double v : t.data) EXPECT_TRUE(std::isfinite(v));
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const lbdem::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BadInput, ClearErrorsNameTheValueAndTheRange) {
  Particles<3> p;
  p.add({0.5, 0.5, 0.5}, {0, 0, 0}, 0.4, 1);
  Contacts<3> c;
  c.add(0, 7, {0.5, 0.5, 0.9}, {0, 0, 1});
  const auto has = [](const std::string& s, const char* what) {
    return s.find(what) != std::string::npos;
  };
  EXPECT_TRUE(has(error_of([&] {
                    run<XYZ>(p, c, {0, 0, 0}, {1, 1, 1}, 0.5, Box{});
                  }),
                  "contact 0 has particle j = 7, allowed -1 (wall) or 0 .. 0"));
  const Contacts<3> none;
  EXPECT_TRUE(has(error_of([&] {
                    run<XYZ>(p, none, {0, 0, 0}, {1, 1, 1}, 0.1, Box{});
                  }),
                  "exact volumes need cells >= d/6"));
  EXPECT_TRUE(has(error_of([&] {
                    run<XYZ>(p, none, {0, 0, 0}, {1, 1, 1}, 0.5, Gauss(-1.0));
                  }),
                  "cg::gauss: width -1 must be finite and > 0"));
  EXPECT_TRUE(has(error_of([&] {
                    run<XYZ>(p, none, {0, 0, 0}, {1, 1, 1}, 0.5, Box{-1});
                  }),
                  "stencil -1 must be in 0 .. 16"));
  EXPECT_TRUE(has(error_of([&] {
                    run<XYZ>(p, none, {0, 0, 0}, {1, -1, 1}, 0.5, Box{});
                  }),
                  "extent along axis 1 is [0, -1]"));
  EXPECT_TRUE(
      has(error_of([&] {
            run<XYZ, Box, RheologyFields>(p, none, {0, 0, 0}, {1, 1, 1}, 0.5, Box{}, {.eta_f = -1});
          }),
          "eta_f = -1 must be finite and >= 0"));
  p.r[0] = -0.1;
  EXPECT_TRUE(has(error_of([&] {
                    run<XYZ>(p, none, {0, 0, 0}, {1, 1, 1}, 0.5, Box{});
                  }),
                  "particle 0 has radius -0.1"));
  FieldTable t(1);
  EXPECT_TRUE(has(error_of([&] { (void)t.column("nope"); }), "no field named 'nope'"));
}

}  // namespace

namespace {

// --- convergence with RVE / kernel width (table in docs/validation-cg.md) ------------------------

TEST(Convergence, PhiAndStressErrorsShrinkWithTheRveWidth) {
  // φ(z) of a cubic lattice (a = 1, r = 0.45) in slabs of width h that are NOT whole lattice
  // periods: the exact box error is the partial layer, ≤ φ0 a/h; centre binning counts whole
  // layers or none, error ~ a/h with a larger constant; smooth kernels decay exponentially.
  const double r = 0.45, phi0 = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const auto p = cubic_lattice(-8, 48, 1.0, r, 1.0);
  const Contacts<3> none;
  std::printf("  h/a   exact-box   centre-box   lucy(c=h)   [max |phi/phi0 - 1| over slabs]\n");
  double prev_exact = 1;
  for (double h : {1.3, 2.3, 4.3, 8.3, 16.3}) {
    const int n = static_cast<int>(std::floor(32.0 / h));
    const Point<3> lo{0, 0, 0.1}, hi{40, 40, 0.1 + n * h};
    const auto e = run<Z>(p, none, lo, hi, h, Box{});
    const auto c = run<Z>(p, none, lo, hi, h, Box{0, Box::Volume::centre});
    const auto l = run<Z>(p, none, lo, hi, h, Lucy(h));
    double we = 0, wc = 0, wl = 0;
    for (index_t i = 0; i < e.n; ++i) {
      we = std::max(we, std::abs(e("phi", i) / phi0 - 1));
      wc = std::max(wc, std::abs(c("phi", i) / phi0 - 1));
      wl = std::max(wl, std::abs(l("phi", i) / phi0 - 1));
    }
    std::printf("  %4.1f  %9.2e   %9.2e    %9.2e\n", h, we, wc, wl);
    EXPECT_LE(we, 1.0 / h) << h;  // at most one partial layer per slab
    EXPECT_LT(we, prev_exact) << h;
    EXPECT_LE(we, wc + 1e-15) << h;  // exact volumes never do worse than centre binning here
    prev_exact = we;
  }
  // Static column: σ_zz against the slab-mean weight (box) and P against the continuum weight
  // (Lucy of cut-off c), interior only.
  const cgtest::Column col;
  std::printf("  h/d   box |szz - W|/(m g/d^2)   lucy(c=h) |P - W_lin|/(m g/d^2)\n");
  const double unit = col.m * col.g;
  double prev_box = 1e9;
  for (double h : {0.7, 1.3, 2.3, 3.7}) {
    const int n = static_cast<int>(std::floor(12.0 / h));
    const auto b =
        run<Z, Box, RheologyFields>(col.p, col.c, {0, 0, 0}, {3, 3, n * h}, h, Box{}, {}, 0b011);
    const auto l =
        run<Z, Lucy, RheologyFields>(col.p, col.c, {0, 0, 0}, {3, 3, 12}, 0.1, Lucy(h), {}, 0b011);
    double wb = 0, wl = 0;
    for (index_t k = 0; k < b.n; ++k)
      wb = std::max(wb, std::abs(b("sc_zz", k) - col.slab_weight(h * k, h * (k + 1))) / unit);
    for (index_t k = 0; k < l.n; ++k) {
      const double z = 0.1 * (k + 0.5);
      if (z < h + 0.5 || z > 11.5 - h) continue;
      wl = std::max(wl, std::abs(l("P", k) - unit * (col.nz - z)) / unit);
    }
    std::printf("  %4.1f  %12.2e              %12.2e\n", h, wb, wl);
    EXPECT_LE(wb, 3.0 / 8 * col.r / h + 1e-12) << h;  // the bound of the static test
    EXPECT_LE(wb, prev_box + 1e-12) << h;
    prev_box = wb;
  }
}

// --- float particle data, 2D shear
// ----------------------------------------------------------------

TEST(RealTypes, FloatViewsGiveTheDoubleResultToFloatPrecision) {
  const auto p = sheared_lattice(0.5, 0.1, 3);
  std::array<std::vector<float>, 3> x, v;
  std::vector<float> r, m;
  for (index_t k = 0; k < p.size(); ++k) {
    for (int a = 0; a < 3; ++a) {
      x[static_cast<std::size_t>(a)].push_back(static_cast<float>(p.x[a][k]));
      v[static_cast<std::size_t>(a)].push_back(static_cast<float>(p.v[a][k]));
    }
    r.push_back(static_cast<float>(p.r[static_cast<std::size_t>(k)]));
    m.push_back(static_cast<float>(p.m[static_cast<std::size_t>(k)]));
  }
  ParticleView<float, 3> pf;
  pf.n = p.size();
  for (int a = 0; a < 3; ++a) {
    pf.x.c[a] = {x[static_cast<std::size_t>(a)].data(), 1};
    pf.v.c[a] = {v[static_cast<std::size_t>(a)].data(), 1};
  }
  pf.radius = {r.data(), 1};
  pf.mass = {m.data(), 1};
  CoarseGrain<float, 3, XYZ, Box> cgf({0.3, 0.3, 0.3}, {10.3, 10.3, 10.3}, 2.0);
  const auto tf = cgf.compute(pf);
  const auto td = run<XYZ>(p, Contacts<3>{}, {0.3, 0.3, 0.3}, {10.3, 10.3, 10.3}, 2.0, Box{});
  for (const char* f : {"phi", "vx", "T", "gamma_dot"})
    for (index_t i = 0; i < td.n; ++i)
      EXPECT_NEAR(tf(f, i), td(f, i), 2e-6 * (std::abs(td(f, i)) + 1)) << f;
}

// Unresolved axes (guide-cg.md, "Fluctuations are about the local linear mean flow"): a bulk or
// profile average must still remove the mean shear and report its rate. Along a non-periodic
// unresolved axis ∂v is the least-squares slope over the RVE's particles; along a periodic one it
// is 0 (the mean of the derivative of a periodic field); with too few particles to fit a slope
// the gradient is undefined, never a defined 0.
TEST(UnresolvedAxes, BulkAndProfileAveragesRecoverAHomogeneousShear) {
  const double gd = 0.7, s = 0.2;
  const auto q = sheared_lattice(gd, s, 21), q0 = sheared_lattice(0.0, s, 21);
  const auto p = sheared_lattice(gd, 0.0, 21);
  const Contacts<3> none;
  const Point<3> lo{0.3, 0.3, 0.3}, hi{10.3, 10.3, 10.3};
  const double vmax = gd * 13;
  // Bulk: one RVE, v_x = γ̇ z fitted exactly; T and σ^k vanish (they were (γ̇ L)²/36 ≈ 4.1
  // and ρ times that before the fix).
  const auto b = run<Bulk, Box, RheologyFields>(p, none, lo, hi, 1.0, Box{}, {.eta_f = 1e-3});
  ASSERT_TRUE(b.defined("gamma_dot", 0));
  EXPECT_NEAR(b("gamma_dot", 0), gd, 1e-12 * gd);
  EXPECT_NEAR(b("gradv_zx", 0), gd, 1e-12 * gd);
  EXPECT_NEAR(b("gradv_xz", 0), 0.0, 1e-12 * gd);
  EXPECT_NEAR(b("T", 0), 0.0, 1e-13 * vmax * vmax);
  EXPECT_NEAR(b("sk_xz", 0), 0.0, 1e-12);
  EXPECT_NEAR(b("sk_xx", 0), 0.0, 1e-12);
  // With noise: everything is linear in v, so T and σ^k are those of the noise alone.
  const auto bn = run<Bulk>(q, none, lo, hi, 1.0, Box{});
  const auto b0 = run<Bulk>(q0, none, lo, hi, 1.0, Box{});
  EXPECT_NEAR(bn("T", 0), b0("T", 0), 1e-10 * s * s);
  EXPECT_NEAR(bn("sk_xz", 0), b0("sk_xz", 0), 1e-10 * s * s);
  EXPECT_NEAR(bn("gradv_zx", 0) - b0("gradv_zx", 0), gd, 1e-12);
  // An x profile (z unresolved, not periodic): ∂_z v_x fitted in each slab.
  const auto px = run<X>(p, none, lo, hi, 2.0, Box{});
  for (index_t i = 0; i < px.n; ++i) {
    ASSERT_TRUE(px.defined("gamma_dot", i)) << i;
    EXPECT_NEAR(px("gamma_dot", i), gd, 1e-12 * gd) << i;
    EXPECT_NEAR(px("T", i), 0.0, 1e-13 * vmax * vmax) << i;
  }
  // UnresolvedGradient::zero: the derivative of the averaged field, 0, a defined value.
  const auto pz = run<X>(p, none, lo, hi, 2.0, Box{}, {true, UnresolvedGradient::zero});
  for (index_t i = 0; i < pz.n; ++i) {
    EXPECT_TRUE(pz.defined("gradv_zx", i));
    EXPECT_EQ(pz("gradv_zx", i), 0.0);
  }
  // Periodic unresolved axes: a periodic v_x(z) = A sin(2π z / L) averages to a zero gradient
  // (its least-squares slope over one period, -3A/(πL)·..., would not be 0).
  auto w = cubic_lattice(0, 12, 1.0, 0.45, 1.0);
  const double A = 0.3, k = 2 * pi / 12;
  for (index_t i = 0; i < w.size(); ++i) w.v[0][i] = A * std::sin(k * w.x[2][i]);
  const auto bp = run<Bulk>(w, none, {0, 0, 0}, {12, 12, 12}, 1.0, Box{}, {}, 0b111);
  EXPECT_TRUE(bp.defined("gradv_zx", 0));
  EXPECT_EQ(bp("gradv_zx", 0), 0.0);
  EXPECT_TRUE(bp.flags[0] & no_shear);
  // One particle, or particles that do not spread along the fitted axis: no slope, flagged.
  Particles<3> one;
  one.add({1, 1, 1}, {1, 0, 0}, 0.4, 1);
  one.add({2, 1, 1}, {3, 0, 0}, 0.4, 1);  // same y and z: ∂_y v and ∂_z v cannot be fitted
  const auto b1 =
      run<Bulk, Box, RheologyFields>(one, none, {0, 0, 0}, {3, 3, 3}, 1.0, Box{}, {.eta_f = 1e-3});
  EXPECT_TRUE(b1.flags[0] & no_gradient);
  EXPECT_FALSE(b1.defined("gamma_dot", 0));
  EXPECT_FALSE(b1.defined("G", 0));
  EXPECT_EQ(b1("gamma_dot", 0), 0.0);
}

TEST(SimpleShear, DisksIn2D) {
  Particles<2> d;
  const double gd = 1.5;
  for (int j = -2; j < 12; ++j)
    for (int i = -2; i < 12; ++i) d.add({i + 0.5, j + 0.5}, {gd * (j + 0.5), 0}, 0.45, 1.0);
  CoarseGrain<double, 2, XY2, Box, RheologyFields> cg({0.3, 0.3}, {8.3, 8.3}, 2.0);
  const auto t = cg.compute(d.view());
  for (index_t i = 0; i < t.n; ++i) {
    EXPECT_NEAR(t("gamma_dot", i), gd, 1e-12);
    EXPECT_NEAR(t("T", i), 0.0, 1e-13);
    EXPECT_NEAR(t("phi", i), std::numbers::pi * 0.45 * 0.45, 1e-14);
  }
}

}  // namespace

namespace {

TEST(Threads, OneAndTwoThreadsGiveBitwiseTheSameFields) {
#if defined(_OPENMP)
  const auto p = sheared_lattice(0.5, 0.1, 17);
  const cgtest::Column col;
  const int before = omp_get_max_threads();
  FieldTable t[2], s[2];
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k + 1);
    t[k] = run<XYZ>(p, Contacts<3>{}, {0.3, 0.3, 0.3}, {10.3, 10.3, 10.3}, 2.0, Box{});
    s[k] = run<Z, Lucy, RheologyFields>(col.p, col.c, {0, 0, 0}, {3, 3, 12}, 0.25, Lucy(2.0), {},
                                        0b011);
  }
  omp_set_num_threads(before);
  // The fixed chunks of the scatter set the order of the additions: bitwise equal.
  for (std::size_t q = 0; q < t[0].data.size(); ++q) EXPECT_EQ(t[0].data[q], t[1].data[q]) << q;
  for (std::size_t q = 0; q < s[0].data.size(); ++q) EXPECT_EQ(s[0].data[q], s[1].data[q]) << q;
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

// The chunks reorder the additions only: one chunk per thread (set_partial_sums(0)) and any fixed
// count agree to round-off; a negative count is refused.
TEST(Threads, ChunkCountChangesTheSumsOnlyByRoundOff) {
  const auto p = sheared_lattice(0.5, 0.1, 17);
  FieldTable t[3];
  const int chunks[3] = {0, 1, 7};
  for (int k = 0; k < 3; ++k) {
    CoarseGrain<double, 3, XYZ, Box> cg({0.3, 0.3, 0.3}, {10.3, 10.3, 10.3}, 2.0);
    cg.set_partial_sums(chunks[k]);
    t[k] = cg.compute(p.view());
  }
  for (int k = 1; k < 3; ++k)
    for (std::size_t q = 0; q < t[0].data.size(); ++q)
      EXPECT_NEAR(t[0].data[q], t[k].data[q], 1e-12 * (1 + std::abs(t[0].data[q]))) << q;
  CoarseGrain<double, 3, XYZ, Box> cg({0.3, 0.3, 0.3}, {10.3, 10.3, 10.3}, 2.0);
  EXPECT_THROW(cg.set_partial_sums(-1), lbdem::InputError);
}

TEST(ContactStress, TwoLinePointsAreEnoughForShortBranches) {
  // Contact line (length L = d/2) against a Gaussian of width w = d: the 2-point rule's error
  // is L^4 f/(4320 f) ~ 3 (L/w)^4 / 4320 = 4.3e-5 relative (quoted in performance-cg.md).
  Particles<3> p;
  p.add({1, 1, 1}, {0, 0, 0}, 0.5, 1);
  p.add({2, 1, 1}, {0, 0, 0}, 0.5, 1);
  Contacts<3> c;
  c.add(0, 1, {1.5, 1, 1}, {-3.0, 0, 0});
  const auto a = run<X>(p, c, {-4, 0, 0}, {7, 3, 3}, 0.1, Gauss(1.0, 4.0, 2));
  const auto b = run<X>(p, c, {-4, 0, 0}, {7, 3, 3}, 0.1, Gauss(1.0, 4.0, 8));
  double worst = 0, peak = 0;
  for (index_t i = 0; i < a.n; ++i) {
    worst = std::max(worst, std::abs(a("sc_xx", i) - b("sc_xx", i)));
    peak = std::max(peak, std::abs(b("sc_xx", i)));
  }
  std::printf("  line points 2 vs 8 (L = w/2): max relative difference %.2e\n", worst / peak);
  EXPECT_LT(worst / peak, 1e-4);
}

}  // namespace

namespace {

TEST(SimpleShear, GradientWrapsAcrossAPeriodicAxis) {
  // v_y = A sin(2π x / L) on a lattice periodic in x: with the wrap, the edge RVEs get the same
  // central difference as the interior ones (the field is periodic, so every RVE is alike up to
  // the phase), i.e. |∂_x v_y| matches the analytic central difference everywhere.
  auto p = cubic_lattice(0, 12, 1.0, 0.45, 1.0);
  const double A = 0.2, L = 12, k = 2 * std::numbers::pi / L;
  for (index_t q = 0; q < p.size(); ++q) p.v[1][q] = A * std::sin(k * p.x[0][q]);
  const auto t = run<X>(p, Contacts<3>{}, {0, 0, 0}, {12, 12, 12}, 2.0, Box{}, {}, 0b001);
  for (index_t i = 0; i < t.n; ++i) {
    // RVE mean of v_y over the two layers x_c ± ½: A sin(k x_c) cos(k/2); central difference
    // over ±h = 2: that times sin(2k)/2.
    const double xc = 2.0 * (i + 0.5);
    const double expect = A * std::cos(k / 2) * std::cos(k * xc) * std::sin(2 * k) / 2;
    EXPECT_NEAR(t("gradv_xy", i), expect, 1e-12) << i;
  }
}

}  // namespace
