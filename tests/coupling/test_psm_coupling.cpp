// The PSM hook inside lbm::Fluid: momentum exchange with the right sign for BGK, TRT and MRT,
// rest stays rest, the solid velocity is imposed, and the torque follows the branch vectors.
#include "lbdem/coupling/psm_coupling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lbdem/lbm.hpp"

namespace {
using namespace lbdem;
using lattice::D2Q9;
using lattice::D3Q19;

template <class L, class Collision, class Scheme>
struct Rig {
  static constexpr int D = L::D;
  using vec = Vec<double, D>;
  using ang = dem::Ang<double, D>;
  using Coupling = coupling::PsmCoupling<L, double, Scheme>;
  using Fluid =
      lbm::Fluid<L, double, Collision, lbm::AA, lbm::NoForce, coupling::PsmHook<L, double, Scheme>>;

  Rig(index_t n, Collision col) : fluid(domain(n), col), psm(fluid.grid(), periodic()) {}

  static lbm::Domain<D> domain(index_t n) {
    lbm::Domain<D> d;
    d.size = {n, n, D == 3 ? n : 1};
    return d;
  }
  static std::array<bool, D> periodic() {
    std::array<bool, D> p;
    p.fill(true);
    return p;
  }
  vec momentum() const {
    vec m = vec::Zero();
    for (const auto& r : fluid.runs())
      for (index_t c = r.begin; c < r.end; ++c) {
        double f[L::Q];
        fluid.populations(c, f);
        for (int i = 0; i < L::Q; ++i)
          for (int a = 0; a < D; ++a) m[a] += f[i] * L::c[i][a];
      }
    return m;
  }
  void step(const std::vector<vec>& x, const std::vector<double>& r, const std::vector<vec>& v,
            const std::vector<ang>& w) {
    psm.map(x, r, v, w);
    fluid.hook() = psm.hook();
    fluid.step();
    psm.reduce();
  }

  Fluid fluid;
  Coupling psm;
};

// Momentum: each fluid step changes the fluid's momentum by exactly minus the hydrodynamic
// forces reported for the particles (the PSM force is the momentum the solid term removes).
template <class L, class Collision, class Scheme>
void check_momentum_exchange(Collision col) {
  using R = Rig<L, Collision, Scheme>;
  using vec = typename R::vec;
  using ang = typename R::ang;
  R rig(16, col);
  std::vector<vec> x{vec::Constant(5.3), vec::Constant(10.6)};
  x[1][0] = 11.2;
  std::vector<double> r{2.7, 2.2};
  std::vector<vec> v{vec::Constant(0.02), vec::Constant(-0.01)};
  v[1][0] = 0.015;
  std::vector<ang> w{ang::Constant(0.004), ang::Constant(-0.003)};
  double worst = 0, scale = 0;
  for (int s = 0; s < 40; ++s) {
    const vec before = rig.momentum();
    rig.step(x, r, v, w);
    const vec after = rig.momentum();
    const vec total = rig.psm.force(0) + rig.psm.force(1);
    worst = std::max(worst, (after - before + total).norm());
    scale = std::max(scale, total.norm());
    for (std::size_t p = 0; p < x.size(); ++p) x[p] += v[p];  // particles move through cells
  }
  EXPECT_GT(scale, 1e-3) << "the particles must feel a real force";
  EXPECT_LT(worst, 1e-13 * 16 * 16 * 16) << Collision::name << " " << Scheme::solid::name;
}

TEST(PsmCoupling, MomentumExchangeBgkTrtMrt3D) {
  using NT = coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski>;
  check_momentum_exchange<D3Q19, lbm::BGK<D3Q19, double>, NT>(lbm::BGK<D3Q19, double>(0.8));
  check_momentum_exchange<D3Q19, lbm::TRT<D3Q19, double>, NT>(lbm::TRT<D3Q19, double>(0.8));
  check_momentum_exchange<D3Q19, lbm::MRT<D3Q19, double>, NT>(lbm::MRT<D3Q19, double>(0.8));
}

TEST(PsmCoupling, MomentumExchangeOperators2D) {
  using Sup =
      coupling::Psm<coupling::PlaneCut, coupling::WeightLinear, coupling::SolidSuperposition>;
  check_momentum_exchange<D2Q9, lbm::BGK<D2Q9, double>, Sup>(lbm::BGK<D2Q9, double>(0.7));
  check_momentum_exchange<D2Q9, lbm::MRT<D2Q9, double>, coupling::PaperPsm>(
      lbm::MRT<D2Q9, double>(0.7));
}

// A particle at rest in fluid at rest: no force, no flow, to round-off.
TEST(PsmCoupling, RestStaysRest) {
  using R = Rig<D3Q19, lbm::BGK<D3Q19, double>, coupling::PaperPsm>;
  R rig(12, lbm::BGK<D3Q19, double>(0.9));
  std::vector<R::vec> x{R::vec(5.5, 6.1, 5.8)};
  std::vector<double> r{3.1};
  std::vector<R::vec> v{R::vec::Zero()};
  std::vector<R::ang> w{R::ang::Zero()};
  for (int s = 0; s < 20; ++s) rig.step(x, r, v, w);
  EXPECT_LT(rig.psm.force(0).norm(), 1e-14);
  EXPECT_LT(rig.psm.torque(0).norm(), 1e-13);
  EXPECT_LT(rig.momentum().norm(), 1e-13);
}

// Inside a large particle translating and rotating, the fluid takes the rigid-body velocity
// u_p + ω × r (B = 1 cells relax fully to the solid), so the reported torque agrees in sign with ω.
TEST(PsmCoupling, ImposesRigidBodyVelocity2D) {
  using R =
      Rig<D2Q9, lbm::BGK<D2Q9, double>,
          coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski>>;
  R rig(40, lbm::BGK<D2Q9, double>(1.0));
  const R::vec c(20.0, 20.0);
  std::vector<R::vec> x{c};
  std::vector<double> r{12.0};
  std::vector<R::vec> v{R::vec(0.01, -0.005)};
  std::vector<R::ang> w{R::ang::Constant(0.002)};
  for (int s = 0; s < 600; ++s) rig.step(x, r, v, w);
  double worst = 0;
  for (index_t yy = 14; yy <= 26; ++yy)
    for (index_t xx = 14; xx <= 26; ++xx) {
      const R::vec rel(double(xx) - c[0], double(yy) - c[1]);
      if (rel.norm() > 6) continue;
      const R::vec expect = v[0] + dem::cross<double, 2>(w[0], rel);
      const auto u = rig.fluid.velocity(xx, yy);
      worst = std::max(worst, std::hypot(u[0] - expect[0], u[1] - expect[1]));
    }
  // A fully covered cell leaves collision with momentum exactly rho u_s; the velocity read after
  // streaming mixes in its neighbours' non-equilibrium parts, an error that grows with r (measured
  // 1.2e-4 at r = 6, 0.5 % of |u_s| ~ 0.023 there). A wrong sign of v or of w x r gives ~2e-2.
  EXPECT_LT(worst, 2e-4);
  // The fluid, dragged around, resists the rotation.
  EXPECT_LT(rig.psm.torque(0)[0], 0.0);
}

TEST(PsmCoupling, RejectsMismatchedInputs) {
  using R = Rig<D2Q9, lbm::BGK<D2Q9, double>, coupling::PaperPsm>;
  R rig(8, lbm::BGK<D2Q9, double>(1.0));
  std::vector<R::vec> x{R::vec(3, 3)};
  std::vector<double> r{1.0};
  std::vector<R::vec> v;
  std::vector<R::ang> w{R::ang::Zero()};
  try {
    rig.psm.map(x, r, v, w);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1 centres but 0 velocities"), std::string::npos)
        << e.what();
  }
}

// A reference hook for the PSM: the scalar update (operator()) in every covered cell, with
// CellKind::replaced demoted to hooked, so the fluid collides everywhere.
template <class L, class Scheme>
struct ScalarReferenceHook {
  static constexpr bool active = true;
  const coupling::PsmCoupling<L, double, Scheme>* state = nullptr;
  std::vector<std::uint8_t>* kinds = nullptr;
  void operator()(const lbm::CellContext<L, double>& ctx) const { state->apply(ctx); }
  [[nodiscard]] const std::uint8_t* cell_kinds() const { return kinds->data(); }
};

// Runs the PSM with the scheme's own hook and with the scalar reference side by side (Guo
// forcing, two moving particles) and returns the largest difference of populations and forces,
// relative to their scales. `jump`: the particles move jump·v per step (v stays the solid
// velocity), so that cells leave the cover with a large ε. `touching`: the second particle
// overlaps the first by 0.3 cells, so that cells are covered by both (CellKind::listed).
template <class L, class Collision, class Scheme>
double psm_against_scalar_reference(Collision col, double jump = 1, bool touching = false) {
  constexpr int D = L::D;
  using vec = Vec<double, D>;
  using ang = dem::Ang<double, D>;
  using Force = lbm::GuoForce<double, D>;
  constexpr index_t n = 20;
  lbm::Domain<D> dom;
  dom.size = {n, n, D == 3 ? n : 1};
  std::array<bool, D> periodic;
  periodic.fill(true);
  Force g;
  g.value[0] = 1e-5;
  lbm::Fluid<L, double, Collision, lbm::AA, Force, coupling::PsmHook<L, double, Scheme>> fast(
      dom, col, g);
  lbm::Fluid<L, double, Collision, lbm::AA, Force, ScalarReferenceHook<L, Scheme>> ref(dom, col, g);
  coupling::PsmCoupling<L, double, Scheme> a(fast.grid(), periodic), b(ref.grid(), periodic);
  std::vector<vec> x{vec::Constant(6.3), vec::Constant(13.1)};
  std::vector<double> r{4.6, 3.9};
  std::vector<vec> v{vec::Constant(0.011), vec::Constant(-0.007)};
  std::vector<ang> w{ang::Constant(0.003), ang::Constant(-0.002)};
  if (touching) {  // both move with the first's velocity and stay in contact
    x[1] = x[0];
    x[1][0] += r[0] + r[1] - 0.3;
    x[1][1] += 0.5;
    v[1] = v[0];
  }
  std::vector<std::uint8_t> kinds;
  long replaced = 0, listed = 0;
  double worst = 0, fscale = 0;
  for (int s = 0; s < 30; ++s) {
    a.map(x, r, v, w);
    b.map(x, r, v, w);
    const std::size_t cells = static_cast<std::size_t>(fast.grid().padded_cells());
    kinds.assign(a.cell_kinds(), a.cell_kinds() + cells);
    for (auto& k : kinds) {
      if (k == static_cast<std::uint8_t>(lbm::CellKind::replaced)) {
        k = static_cast<std::uint8_t>(lbm::CellKind::hooked);
        ++replaced;
      }
      listed += k == static_cast<std::uint8_t>(lbm::CellKind::listed);
    }
    fast.hook() = a.hook();
    ref.hook() = {&b, &kinds};
    fast.step();
    ref.step();
    a.reduce();
    b.reduce();
    for (std::size_t p = 0; p < x.size(); ++p) {
      fscale = std::max(fscale, b.force(index_t(p)).norm());
      worst = std::max(worst, (a.force(index_t(p)) - b.force(index_t(p))).norm());
      x[p] += jump * v[p];
    }
  }
  EXPECT_GT(replaced, 30 * (D == 3 ? 200 : 40)) << "the particles must cover cells fully";
  if (touching && !Scheme::single_cover) {
    EXPECT_GT(listed, 30 * (D == 3 ? 10 : 2)) << "the particles must share cells";
  }
  if (Scheme::single_cover) {
    EXPECT_EQ(listed, 0) << "one particle per cell lists no cell";
  }
  EXPECT_GT(fscale, 1e-3);
  worst /= fscale;
  for (const auto& run : fast.runs())
    for (index_t c = run.begin; c < run.end; ++c) {
      double fa[L::Q], fb[L::Q];
      fast.populations(c, fa);
      ref.populations(c, fb);
      for (int i = 0; i < L::Q; ++i)
        worst = std::max(worst, std::abs(fa[i] - fb[i]) / (L::w[i]));  // f_i ~ w_i
    }
  return worst;
}

// Cells fully covered by one particle (B = 1) skip the fluid collision (CellKind::replaced): the
// PSM blend (1 − B) Ω^fluid keeps none of it. With several particles per cell allowed (cells
// one particle covers in the vector loop, shared ones in the scalar update) the fluid state and
// the forces equal the reference's to round-off. (They were
// equal bit for bit under g++ 12 -O3 until -fno-math-errno changed its code generation: the two
// fluids are separate instantiations, and g++ contracts multiply-adds in each as it sees fit,
// which gave 3.3e-15. The bound is 1e-13; marking the cells at ε ≥ 0.999 instead of ε ≥ 1 gives
// 9e-7 to 2e-4.)
TEST(PsmCoupling, FullyCoveredCellsSkipTheCollisionExactly) {
  using NT = coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski>;
  using Sup =
      coupling::Psm<coupling::EdgeLength, coupling::WeightLinear, coupling::SolidSuperposition>;
  EXPECT_LT((psm_against_scalar_reference<D3Q19, lbm::MRT<D3Q19, double>, NT>(
                lbm::MRT<D3Q19, double>(0.7))),
            1e-13);
  EXPECT_LT((psm_against_scalar_reference<D3Q19, lbm::BGK<D3Q19, double>, Sup>(
                lbm::BGK<D3Q19, double>(0.8))),
            1e-13);
  EXPECT_LT(
      (psm_against_scalar_reference<D2Q9, lbm::BGK<D2Q9, double>, NT>(lbm::BGK<D2Q9, double>(0.6))),
      1e-13);
}

// One particle per cell (the paper's scheme) updates covered cells in the fluid's vector loop
// from per-cell arrays (PsmHook::cell). It must agree with the scalar update to round-off: the
// two compile to different instruction orders (fused multiply-adds), nothing else. A wrong
// weight, solid velocity or force slot in the vector path differs by > 1e-6.
TEST(PsmCoupling, VectorizedSingleCoverEqualsScalarUpdate) {
  using Paper = coupling::PaperPsm;
  using SingleNT =
      coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski, true>;
  static_assert(coupling::PsmHook<D3Q19, double, Paper>::vectorized);
  EXPECT_LT((psm_against_scalar_reference<D3Q19, lbm::BGK<D3Q19, double>, Paper>(
                lbm::BGK<D3Q19, double>(0.8))),
            1e-12);
  EXPECT_LT((psm_against_scalar_reference<D3Q19, lbm::TRT<D3Q19, double>, SingleNT>(
                lbm::TRT<D3Q19, double>(0.7))),
            1e-12);
  EXPECT_LT((psm_against_scalar_reference<D2Q9, lbm::MRT<D2Q9, double>, Paper>(
                lbm::MRT<D2Q9, double>(0.6))),
            1e-12);
}

// The vector loop sweeps a row's whole span from its first to its last covered cell
// (lbm::VectorCellHook), uncovered cells included: those must keep the fluid collision, so the
// map must clear ε where a particle has left. Particles jumping 0.3-0.4 cells per step leave
// cells at a large ε; with the reset dropped, the stale ε gives differences of 0.02-0.04.
TEST(PsmCoupling, SpanSweepLeavesUncoveredCellsToTheFluid) {
  using Paper = coupling::PaperPsm;
  static_assert(lbm::VectorCellHook<coupling::PsmHook<D3Q19, double, Paper>, D3Q19, double>);
  EXPECT_LT((psm_against_scalar_reference<D3Q19, lbm::BGK<D3Q19, double>, Paper>(
                lbm::BGK<D3Q19, double>(0.8), 40)),
            1e-12);
  EXPECT_LT((psm_against_scalar_reference<D2Q9, lbm::TRT<D2Q9, double>, Paper>(
                lbm::TRT<D2Q9, double>(0.7), 40)),
            1e-12);
}

// With several particles per cell (Noble-Torczynski), cells one particle covers take the vector
// loop and cells two particles share (CellKind::listed) the scalar update within the same span.
// Two touching spheres (disks): the fluid and the forces agree with the scalar update
// everywhere to round-off. Forcing a listed cell through the vector path instead keeps only one
// of its particles and differs by far more.
TEST(PsmCoupling, SharedCellsTakeTheScalarUpdateInsideAVectorSpan) {
  using NT = coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski>;
  using Sup =
      coupling::Psm<coupling::EdgeLength, coupling::WeightLinear, coupling::SolidSuperposition>;
  EXPECT_LT((psm_against_scalar_reference<D3Q19, lbm::BGK<D3Q19, double>, NT>(
                lbm::BGK<D3Q19, double>(0.8), 1, true)),
            1e-12);
  EXPECT_LT((psm_against_scalar_reference<D3Q19, lbm::MRT<D3Q19, double>, Sup>(
                lbm::MRT<D3Q19, double>(0.7), 1, true)),
            1e-12);
  EXPECT_LT((psm_against_scalar_reference<D2Q9, lbm::TRT<D2Q9, double>, NT>(
                lbm::TRT<D2Q9, double>(0.6), 1, true)),
            1e-12);
}

// The weightings keep W(1, τ) = 1 exactly (what CellKind::replaced relies on), over τ.
TEST(PsmCoupling, WeightingsAreExactlyOneWhenFullyCovered) {
  for (double tau = 0.5001; tau < 3; tau *= 1.01) {
    EXPECT_EQ(coupling::WeightTau::weight(1.0, tau), 1.0) << tau;
    EXPECT_EQ(coupling::WeightTau::weight(1.0f, float(tau)), 1.0f) << tau;
    EXPECT_EQ(coupling::WeightLinear::weight(1.0, tau), 1.0) << tau;
  }
  static_assert(coupling::full_at_one<coupling::WeightTau>);
  static_assert(coupling::full_at_one<coupling::WeightLinear>);
}

}  // namespace
