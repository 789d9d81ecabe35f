// Lid-driven cavity against Ghia, Ghia & Shin 1982 (J. Comput. Phys. 48:387), Tables I and II,
// CI size: N = 48 at Re = 100 (the N = 128 runs at Re = 100 and 400 carry the validation label).
// The bound 0.015 U_lid is about 2x the measured deviation (0.007) and is exceeded by a wrong
// viscosity (Re = 200 against the Re = 100 table) or a lid without the wall-velocity term.
#include <gtest/gtest.h>

#include <cstdio>

#include "cavity.hpp"

namespace {

using namespace lbdem::lbm;
using lbdem::lattice::D2Q9;

constexpr int kN = 48;
constexpr double kBound = 0.015;

TEST(CavityCI, BGKMatchesGhiaRe100) {
  const auto r = lbdem_test::run_cavity<BGK<D2Q9, double>>(kN, 100, 0.1, 100, 40000);
  std::printf(
      "[cavity] N=%d Re=100 BGK: max |u - Ghia| = %.4f, max |v - Ghia| = %.4f (%lld steps)\n", kN,
      r.dev_u, r.dev_v, r.steps);
  EXPECT_LT(r.dev_u, kBound);
  EXPECT_LT(r.dev_v, kBound);
}

TEST(CavityCI, TRTAndMRTMatchGhiaRe100TwoGrid) {
  const auto t = lbdem_test::run_cavity<TRT<D2Q9, double>, TwoGrid>(kN, 100, 0.1, 100, 40000);
  const auto m = lbdem_test::run_cavity<MRT<D2Q9, double>, TwoGrid>(kN, 100, 0.1, 100, 40000);
  std::printf("[cavity] N=%d Re=100 TRT: %.4f %.4f; MRT: %.4f %.4f\n", kN, t.dev_u, t.dev_v,
              m.dev_u, m.dev_v);
  EXPECT_LT(std::max(t.dev_u, t.dev_v), kBound);
  EXPECT_LT(std::max(m.dev_u, m.dev_v), kBound);
}

TEST(CavityCI, FloatMatchesGhiaRe100) {
  const auto r = lbdem_test::run_cavity<BGK<D2Q9, float>, AA, float>(kN, 100, 0.1, 100, 40000);
  std::printf("[cavity] N=%d Re=100 BGK float: %.4f %.4f\n", kN, r.dev_u, r.dev_v);
  EXPECT_LT(std::max(r.dev_u, r.dev_v), kBound);
}

TEST(CavityCI, TheBoundCatchesAWrongViscosity) {
  // Negative control: the Re = 200 flow compared with the Re = 100 table must fail the bound.
  const auto r = lbdem_test::run_cavity<BGK<D2Q9, double>>(kN, 200, 0.1, 100, 40000);
  std::printf("[cavity] negative control Re=200 vs Re=100 table: %.4f %.4f\n", r.dev_u, r.dev_v);
  EXPECT_GT(std::max(r.dev_u, r.dev_v), kBound);
}

}  // namespace
