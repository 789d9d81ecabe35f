// Isotropy of the velocity sets. A lattice with weights w_i and speeds c_i reproduces the
// Maxwellian's velocity moments up to order n when
//   sum_i w_i c_ia...c_in = moment of the continuous Gaussian with variance cs^2,
// i.e. 1, 0, cs^2 d_ab, 0, cs^4 (d_ab d_cd + d_ac d_bd + d_ad d_bc) for orders 0..4
// (Qian, d'Humieres & Lallemand 1992; Kruger et al. 2017, "The Lattice Boltzmann Method", §3.4).
// D2Q9, D3Q19 and D3Q27 all satisfy orders 0..4 (tested here for every index combination). They
// differ at 6th order: D3Q19 has no corner velocities, so sum w cx^2 cy^2 cz^2 = 0 instead of
// cs^6 -- the moment third-order equilibria / cumulant operators need; D3Q27 has it.
#include "lbdem/lattice.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace {

using namespace lbdem::lattice;

template <class L>
double moment(const std::array<int, 6>& axes, int order) {
  double s = 0;
  for (int i = 0; i < L::Q; ++i) {
    double p = L::w[i];
    for (int k = 0; k < order; ++k) p *= L::c[i][axes[static_cast<std::size_t>(k)]];
    s += p;
  }
  return s;
}

double delta(int a, int b) { return a == b ? 1.0 : 0.0; }

template <class L>
class LatticeIsotropy : public ::testing::Test {};
using Lattices = ::testing::Types<D2Q9, D3Q19, D3Q27>;
TYPED_TEST_SUITE(LatticeIsotropy, Lattices);

TYPED_TEST(LatticeIsotropy, ZerothAndFirstOrder) {
  using L = TypeParam;
  EXPECT_NEAR(moment<L>({}, 0), 1.0, 1e-15);
  for (int a = 0; a < L::D; ++a) EXPECT_NEAR(moment<L>({a}, 1), 0.0, 1e-15) << "axis " << a;
}

TYPED_TEST(LatticeIsotropy, SecondOrderIsCs2Delta) {
  using L = TypeParam;
  for (int a = 0; a < L::D; ++a)
    for (int b = 0; b < L::D; ++b)
      EXPECT_NEAR(moment<L>({a, b}, 2), L::cs2 * delta(a, b), 1e-15) << a << b;
}

TYPED_TEST(LatticeIsotropy, ThirdOrderVanishes) {
  using L = TypeParam;
  for (int a = 0; a < L::D; ++a)
    for (int b = 0; b < L::D; ++b)
      for (int c = 0; c < L::D; ++c) EXPECT_NEAR(moment<L>({a, b, c}, 3), 0.0, 1e-15);
}

TYPED_TEST(LatticeIsotropy, FourthOrderIsIsotropic) {
  using L = TypeParam;
  const double cs4 = L::cs2 * L::cs2;
  for (int a = 0; a < L::D; ++a)
    for (int b = 0; b < L::D; ++b)
      for (int c = 0; c < L::D; ++c)
        for (int d = 0; d < L::D; ++d) {
          const double want = cs4 * (delta(a, b) * delta(c, d) + delta(a, c) * delta(b, d) +
                                     delta(a, d) * delta(b, c));
          EXPECT_NEAR(moment<L>({a, b, c, d}, 4), want, 1e-15) << a << b << c << d;
        }
}

TYPED_TEST(LatticeIsotropy, FifthOrderVanishes) {
  using L = TypeParam;
  for (int a = 0; a < L::D; ++a)
    for (int b = 0; b < L::D; ++b) EXPECT_NEAR(moment<L>({a, a, a, b, b}, 5), 0.0, 1e-15);
}

TYPED_TEST(LatticeIsotropy, OppositesAndRestVelocity) {
  using L = TypeParam;
  for (int i = 0; i < L::Q; ++i) {
    EXPECT_EQ(L::opposite[L::opposite[i]], i);
    for (int a = 0; a < L::D; ++a) EXPECT_EQ(L::c[L::opposite[i]][a], -L::c[i][a]);
  }
  EXPECT_DOUBLE_EQ(L::cs2, 1.0 / 3.0);
}

TEST(LatticeSixthOrder, D3Q27HasTheTripleProductMomentD3Q19DoesNot) {
  const double cs6 = 1.0 / 27.0;
  EXPECT_NEAR(moment<D3Q27>({0, 0, 1, 1, 2, 2}, 6), cs6, 1e-16);
  EXPECT_NEAR(moment<D3Q19>({0, 0, 1, 1, 2, 2}, 6), 0.0, 1e-16);  // the known D3Q19 gap
  // Both (and D2Q9) miss the full sixth-order isotropy sum w cx^6 = 15 cs^6.
  EXPECT_GT(std::abs(moment<D3Q27>({0, 0, 0, 0, 0, 0}, 6) - 15 * cs6), 0.1);
  EXPECT_GT(std::abs(moment<D2Q9>({0, 0, 0, 0, 0, 0}, 6) - 15 * cs6), 0.1);
}

static_assert(Lattice<D2Q9> && Lattice<D3Q19> && Lattice<D3Q27>);
struct NotALattice {
  static constexpr int D = 2;
};
static_assert(!Lattice<NotALattice>, "a type without velocities is not a lattice");

}  // namespace
