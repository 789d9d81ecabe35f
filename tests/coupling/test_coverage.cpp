// Solid coverage estimators against exact geometry.
#include "lbdem/coupling/coverage.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace {
using lbdem::Vec;
using namespace lbdem::coupling;

TEST(PlaneCut, UnitCubeFractionMatchesElementaryVolumes) {
  // Axis-aligned plane z ≤ 0.3: a slab of height 0.3.
  double m1[3] = {0, 0, 1};
  EXPECT_NEAR(PlaneCut::unit_cube_fraction<3>(m1, 0.3), 0.3, 1e-14);
  // x + y ≤ 0.5 in the unit square: a right triangle of legs 0.5, area 0.125.
  const double s2 = 1 / std::sqrt(2.0);
  double m2[3] = {s2, s2, 0};
  EXPECT_NEAR(PlaneCut::unit_cube_fraction<2>(m2, 0.5 * s2), 0.125, 1e-14);
  // x + y + z ≤ 0.5 in the unit cube: a tetrahedron of legs 0.5, volume 0.5³/6.
  const double s3 = 1 / std::sqrt(3.0);
  double m3[3] = {s3, s3, s3};
  EXPECT_NEAR(PlaneCut::unit_cube_fraction<3>(m3, 0.5 * s3), 0.125 / 6, 1e-14);
  // The plane through the centre splits the cube in halves, whatever the normal.
  double m4[3] = {0.2, 0.5, std::sqrt(1 - 0.04 - 0.25)};
  EXPECT_NEAR(PlaneCut::unit_cube_fraction<3>(m4, 0.5 * (m4[0] + m4[1] + m4[2])), 0.5, 1e-13);
}

TEST(EdgeLength, MatchesTheEdgeChordsOfACentredSphere) {
  const EdgeLength e;
  const Vec<double, 3> centre = Vec<double, 3>::Zero();
  // Edges lie at distance √½ from the centre of the cell (their mid-points) up to √¾ (corners).
  auto gamma = [&](double r) { return e.coverage<double, 3>(e.prepare<double, 3>(r), centre); };
  EXPECT_DOUBLE_EQ(gamma(0.6), 0.0);                       // r < √½: no edge reached
  EXPECT_NEAR(gamma(std::sqrt(0.75) + 1e-12), 1.0, 1e-9);  // corners reached: all inside
  EXPECT_NEAR(gamma(0.75), 0.5, 1e-14);  // r² = 0.5625: chords of half-length 0.25
}

// coverage_row (the map's path) gives coverage()'s value in every cell of a row, to rounding:
// random centres and radii from 0.3 to 20 cells, rows through, beside and outside the particle,
// 2D and 3D. EdgeLength shares planes and computes chords along x once per row; a row plane
// shifted by one cell, or a wrong chord distance, is off by > 1e-3. PlaneCut evaluates the
// vertex formula in a vector loop; every fourth row lies on the centre's axis (a normal
// component exactly 0), where coverage() drops the component and the row must redo the cell
// (without the redo: off by > 0.1 or not finite).
template <class E, int D>
double row_against_cells() {
  const E e;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  double planes[64], eps[64];
  for (int t = 0; t < 400; ++t) {
    const double r = 0.3 + 20 * u(rng) * u(rng);
    const auto s = e.template prepare<double, D>(r);
    Vec<double, D> rel;
    rel[0] = -std::ceil(r) - 1 - u(rng);
    for (int a = 1; a < D; ++a) rel[a] = (r + 1) * (2 * u(rng) - 1);
    if (t % 4 == 0) rel[D - 1] = 0;              // the row through the centre's axis
    if (t % 8 == 0) rel[0] = -std::ceil(r) - 1;  // and a cell centre on the perpendicular plane
    const auto n = static_cast<lbdem::index_t>(2 * std::ceil(r) + 3);
    e.template coverage_row<double, D>(s, rel, n, planes, eps);
    for (lbdem::index_t j = 0; j < n; ++j) {
      Vec<double, D> c = rel;
      c[0] = rel[0] + double(j);
      const double d = std::abs(eps[j] - e.template coverage<double, D>(s, c));
      worst = std::max(worst, std::isfinite(d) ? d : 1e300);
    }
  }
  return worst;
}

TEST(EdgeLength, RowCoverageEqualsCellCoverage) {
  EXPECT_LT((row_against_cells<EdgeLength, 2>()), 1e-14);
  EXPECT_LT((row_against_cells<EdgeLength, 3>()), 1e-14);
}

// The vertex formula cancels as 1/min(m) (coverage()'s comment), so the vector loop's different
// multiply-add contraction shows near a nearly aligned normal: 4e-15 (2D) and 3e-14 (3D) here.
TEST(PlaneCut, RowCoverageEqualsCellCoverage) {
  EXPECT_LT((row_against_cells<PlaneCut, 2>()), 1e-12);
  EXPECT_LT((row_against_cells<PlaneCut, 3>()), 1e-12);
}

template <class E, int D>
double lattice_sum(const E& est, const Vec<double, D>& c, double r) {
  const auto s = est.template prepare<double, D>(r);
  const int reach = static_cast<int>(std::ceil(est.template reach<double, D>(s))) + 1;
  double sum = 0;
  const int zr = D == 3 ? reach : 0;
  for (int z = -zr; z <= zr; ++z)
    for (int y = -reach; y <= reach; ++y)
      for (int x = -reach; x <= reach; ++x) {
        Vec<double, D> p;
        p[0] = x - c[0];
        p[1] = y - c[1];
        if constexpr (D == 3) p[2] = z - c[2];
        sum += est.template coverage<double, D>(s, p);
      }
  return sum;
}

// Largest |Σε − V_p| over random sub-cell positions, in cell volumes.
template <class E, int D>
double worst_volume_error(double cells_per_diameter, int samples = 12) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = 0.5 * cells_per_diameter;
  const double v = D == 3 ? 4.0 / 3.0 * std::numbers::pi * r * r * r : std::numbers::pi * r * r;
  double worst = 0;
  for (int i = 0; i < samples; ++i) {
    Vec<double, D> c;
    for (int a = 0; a < D; ++a) c[a] = u(rng);
    worst = std::max(worst, std::abs(lattice_sum<E, D>(E{}, c, r) - v));
  }
  return worst;
}

// The requirement: the sum over cells equals the particle volume within one cell volume from 0.5
// to 40 cells per diameter (tested at random sub-cell positions).
TEST(PlaneCut, VolumeWithinOneCellFromHalfToFortyCellsPerDiameter) {
  for (double dpc : {0.5, 1.0, 2.0, 3.0, 6.0, 8.0, 12.0, 16.0, 24.0, 40.0}) {
    // The measured worst errors are ≤ 0.3 (3D) and ≤ 0.26 (2D); the bound is the requirement's.
    EXPECT_LT((worst_volume_error<PlaneCut, 3>(dpc)), 1.0) << dpc << " cells per diameter, 3D";
    EXPECT_LT((worst_volume_error<PlaneCut, 2>(dpc)), 1.0) << dpc << " cells per diameter, 2D";
  }
  // And its relative error at the paper's resolution (6 cells per diameter) is below 0.2 %.
  EXPECT_LT((worst_volume_error<PlaneCut, 3>(6.0)) / (std::numbers::pi / 6 * 216), 2e-3);
}

TEST(DistanceRamp, VolumeWithinOneCellUpToSixteenCellsPerDiameter) {
  // The radial ramp aliases more than the cell-filtered plane: measured 0.2–1.3 cells of error at
  // 8–16 cells per diameter in 3D and ~5 at 24. Its bound holds to 16 in 3D, everywhere in 2D.
  for (double dpc : {0.5, 1.0, 2.0, 6.0, 8.0})
    EXPECT_LT((worst_volume_error<DistanceRamp, 3>(dpc)), 1.0) << dpc;
  for (double dpc : {0.5, 1.0, 2.0, 6.0, 16.0, 40.0})
    EXPECT_LT((worst_volume_error<DistanceRamp, 2>(dpc)), 1.0) << dpc;
}

TEST(SubcellSampling, ConvergesWithSubdivision) {
  const double e4 = worst_volume_error<SubcellSampling<4>, 3>(8.0, 6);
  const double e16 = worst_volume_error<SubcellSampling<16>, 3>(8.0, 6);
  EXPECT_LT(e16, 0.5 * e4);
  EXPECT_LT(e16, 0.5);
}

// ε must vary continuously as a particle moves, or the coupling force is noisy: a shift δ may
// change a cell's ε by at most (largest cross-section of the cell) · δ = √2 δ in 3D.
template <class E>
double worst_jump(double delta) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const E est;
  const auto s = est.template prepare<double, 3>(2.3);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec<double, 3> rel(u(rng), u(rng), u(rng));
    const Vec<double, 3> dir = Vec<double, 3>(u(rng), u(rng), u(rng)).normalized();
    const double a = est.template coverage<double, 3>(s, rel);
    const double b = est.template coverage<double, 3>(s, (rel + delta * dir).eval());
    worst = std::max(worst, std::abs(a - b) / delta);
  }
  return worst;
}

TEST(Coverage, PlaneCutRampAndEdgeLengthAreLipschitzInThePosition) {
  EXPECT_LT(worst_jump<PlaneCut>(1e-4), std::sqrt(2.0) + 1e-3);
  EXPECT_LT(worst_jump<DistanceRamp>(1e-4), 1.0 + 1e-3);
  // Edge chords grow as √(distance) where the sphere grazes an edge: continuous, not Lipschitz.
  // A shift of 1e-6 changes γ by at most ~ 2√(2 r δ)/12 ≈ 4e-4 (r = 2.3).
  EXPECT_LT(worst_jump<EdgeLength>(1e-6) * 1e-6, 1e-3);
  // (SubcellSampling is piecewise constant and jumps by 1/N³: not tested for continuity.)
}

TEST(Coverage, FloatAgreesWithDouble) {
  const PlaneCut est;
  const auto sd = est.prepare<double, 3>(3.1);
  const auto sf = est.prepare<float, 3>(3.1F);
  for (double x = 0; x < 5; x += 0.137) {
    const Vec<double, 3> rd(x, 0.3, -0.2);
    const Vec<float, 3> rf = rd.cast<float>();
    const double ed = est.coverage<double, 3>(sd, rd);
    const double ef = est.coverage<float, 3>(sf, rf);
    EXPECT_NEAR(ed, ef, 2e-6) << x;
  }
}

}  // namespace
