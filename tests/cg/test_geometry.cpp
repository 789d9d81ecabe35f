// Exact disk/sphere ∩ box geometry of the box kernel (cg/overlap.hpp) and segment clipping.
#include "lbdem/cg/overlap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "lbdem/cg/kernels.hpp"

namespace {

using namespace lbdem::cg;
constexpr double pi = std::numbers::pi;

// Independent reference: the chord length integrated over y = -r cos θ by a midpoint rule in
// long double (the substitution removes the square-root end behaviour; the kinks where the chord
// meets z = c cost O(h²) ~ 1e-11 here).
long double disk_corner_brute(double r, double b, double c, int n) {
  long double area = 0;
  const long double h = std::acos(std::max(-1.0L, -(long double)b / r)) / n;  // θ up to y = b
  for (int i = 0; i < n; ++i) {
    const long double th = (i + 0.5L) * h;
    const long double half = r * std::sin(th);
    const long double top = std::min<long double>(half, c);
    if (top > -half) area += (top + half) * r * std::sin(th) * h;
  }
  return area;
}

TEST(DiskCornerArea, MatchesClosedFormCases) {
  const double r = 1.3;
  EXPECT_NEAR(geom::disk_corner_area(r, 5, 5), pi * r * r, 1e-14);
  EXPECT_NEAR(geom::disk_corner_area(r, 0, 5), 0.5 * pi * r * r, 1e-14);
  EXPECT_NEAR(geom::disk_corner_area(r, 0, 0), 0.25 * pi * r * r, 1e-14);
  EXPECT_EQ(geom::disk_corner_area(r, -r, 1), 0.0);
  // Circular segment below the chord at y = b: r² acos(-b/r) + b sqrt(r² - b²).
  const double b = 0.4;
  EXPECT_NEAR(geom::disk_corner_area(r, b, 9),
              r * r * std::acos(-b / r) + b * std::sqrt(r * r - b * b), 1e-13);
}

TEST(DiskCornerArea, MatchesBruteForceForGeneralCorners) {
  const double r = 1.0;
  for (double b : {-0.8, -0.3, 0.0, 0.45, 0.9})
    for (double c : {-0.7, -0.1, 0.2, 0.6, 0.95}) {
      const double ref = static_cast<double>(disk_corner_brute(r, b, c, 200000));
      EXPECT_NEAR(geom::disk_corner_area(r, b, c), ref, 1e-9) << "b=" << b << " c=" << c;
    }
}

TEST(SphereCornerVolume, ExactSymmetricCases) {
  const double r = 0.7, v = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(geom::sphere_corner_volume(r, 1, 1, 1), v, 1e-15);
  EXPECT_NEAR(geom::sphere_corner_volume(r, 0, 1, 1), v / 2, 1e-15);
  EXPECT_NEAR(geom::sphere_corner_volume(r, 0, 0, 1), v / 4, 1e-13 * v);
  EXPECT_NEAR(geom::sphere_corner_volume(r, 0, 0, 0), v / 8, 1e-13 * v);
  // Cap of height hc: π hc² (3r - hc)/3, through the one-cut path and the order of arguments.
  const double a = 0.25, hc = r + a;
  EXPECT_NEAR(geom::sphere_corner_volume(r, 9, a, 9), pi * hc * hc * (3 * r - hc) / 3, 1e-15);
}

TEST(SphereCornerVolume, TwoPlaneClosedFormMatches30DigitQuadrature) {
  // Reference values: mpmath 1.3 quad (30 digits) of the circular-segment area over z, split at
  // the tangency points z = ±sqrt(1 - b²) (computed once, when this test was written).
  const std::array<std::array<double, 3>, 9> ref{{{-0.00378186, -0.852416, 0.032135216225358856758},
                                                  {-0.0855904, -0.138603, 0.72037874793708866336},
                                                  {0.3, 0.2, 1.9316270190438656787},
                                                  {0, 0, 1.0471975511965977462},
                                                  {0.95, -0.9, 0.030368728984701321385},
                                                  {-0.7, 0.999, 0.25446900494077332347},
                                                  {0.5, 0.5, 2.9425771076014513391},
                                                  {-0.999, 0.1, 3.1405454560386022185e-6},
                                                  {1e-9, 0.3, 1.5042992844555833877}}};
  for (const auto& [b, c, v] : ref) {
    EXPECT_NEAR(geom::unit_sphere_two_plane_volume(b, c), v, 2e-15 * std::max(1.0, v))
        << b << " " << c;
    // Through the general entry point, scaled, in every argument order.
    const double r = 0.37, s = r * r * r;
    EXPECT_NEAR(geom::sphere_corner_volume(r, r * b, r * c, 5), s * v, 4e-15 * s);
    EXPECT_NEAR(geom::sphere_corner_volume(r, 5, r * c, r * b), s * v, 4e-15 * s);
  }
}

TEST(SphereCornerVolume, ComplementIdentitiesHoldToQuadratureAccuracy) {
  // C(a,b,c) + C(-a,b,c) = C(∞,b,c) and C(∞,b,c) + C(∞,-b,c) = C(∞,∞,c): different breakpoint
  // structures on each side, so these check the quadrature, not just symmetry.
  const double r = 1.0, v = 4.0 / 3.0 * pi;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-0.99, 0.99);
  for (int k = 0; k < 200; ++k) {
    const double a = u(gen), b = u(gen), c = u(gen);
    const double sum =
        geom::sphere_corner_volume(r, a, b, c) + geom::sphere_corner_volume(r, -a, b, c);
    EXPECT_NEAR(sum, geom::sphere_corner_volume(r, 9, b, c), 1e-9 * v) << a << " " << b << " " << c;
    const double s2 =
        geom::sphere_corner_volume(r, 9, b, c) + geom::sphere_corner_volume(r, 9, -b, c);
    const double hc = r + c;
    EXPECT_NEAR(s2, pi * hc * hc * (3 * r - hc) / 3, 1e-9 * v);
  }
}

TEST(SphereCornerVolume, MatchesIndependentSliceIntegration) {
  // Reference: the closed-form disk area integrated over x = -cos θ by a 200000-point midpoint
  // rule in long double (error ~1e-10).
  const double r = 1.0;
  for (auto [a, b, c] : {std::array<double, 3>{0.3, -0.2, 0.5},
                         {-0.6, 0.1, 0.7},
                         {0.8, 0.8, -0.4},
                         {0.05, -0.01, 0.02}}) {
    long double ref = 0;
    const int n = 200000;
    const long double h = std::acos(-(long double)a) / n;  // θ up to x = a
    for (int i = 0; i < n; ++i) {
      const long double th = (i + 0.5L) * h;
      ref += geom::disk_corner_area(static_cast<double>(std::sin(th)), b, c) * std::sin(th) * h;
    }
    EXPECT_NEAR(geom::sphere_corner_volume(r, a, b, c), static_cast<double>(ref), 1e-9)
        << a << " " << b << " " << c;
  }
}

TEST(ClipSegment, FractionsSumToTheInsideLengthAndFollowTheCells) {
  const auto g = Grid<3>::make({0, 0, 0}, {3, 3, 3}, 0b111, 1.0);
  double sum = 0;
  std::array<double, 27> frac{};
  detail::clip_segment(g, std::array<double, 3>{0.5, 0.5, 0.5},
                       std::array<double, 3>{2.5, 0.5, 0.5}, [&](lbdem::index_t c, double w) {
                         sum += w;
                         frac[static_cast<std::size_t>(c)] += w;
                       });
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(frac[0], 0.25, 1e-15);
  EXPECT_NEAR(frac[1], 0.5, 1e-15);
  EXPECT_NEAR(frac[2], 0.25, 1e-15);
  // Half outside the domain: only the inside half is counted.
  sum = 0;
  detail::clip_segment(g, std::array<double, 3>{-1.0, 1.5, 1.5},
                       std::array<double, 3>{1.0, 1.5, 1.5},
                       [&](lbdem::index_t, double w) { sum += w; });
  EXPECT_NEAR(sum, 0.5, 1e-15);
}

TEST(BoxKernel, CellPartsOfASphereAddUpToItsVolume) {
  const auto g = Grid<3>::make({0, 0, 0}, {4, 4, 4}, 0b111, 0.5);
  const Box box;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(1.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    double sum = 0;
    box.particle(g, std::array<double, 3>{u(gen), u(gen), u(gen)}, 0.6,
                 [&](lbdem::index_t, double w) { sum += w; });
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

}  // namespace
