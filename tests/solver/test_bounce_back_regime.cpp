// Bounce-back with moving particles refuses, up front and with the reason, the regime in which
// the settling study measured it to diverge (BounceBack::check; the runs are tabulated in
// docs/validation-coupling.md): a base τ below 0.6 with BGK or MRT, and the TRT operator.
// Fixed particles, and a run the user asked for with Settings::allow_unstable_coupling, pass. A
// particle state that turns non-finite during a run stops it with the step and the particle.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "../support/periodic_box.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"

namespace {
using namespace lbdem;
using lattice::D3Q19;
using BB = coupling::BounceBack<coupling::ForceWen>;
template <class C>
using Model = solver::Model<double, D3Q19, C, lbm::AA, dem::PaperLaw, BB>;

using Bgk = lbm::BGK<D3Q19, double>;
using Mrt = lbm::MRT<D3Q19, double>;
using Trt = lbm::TRT<D3Q19, double>;

constexpr int kBox = 16;

/// A glass sphere (ρ_s/ρ_f = 2.5, radius 3 cells) at the centre of a periodic box of fluid at rest.
template <class C>
struct Sphere {
  static constexpr double dx = 1e-3, nu = 1e-6;
  solver::Solver<Model<C>> s;
  Sphere(double tau, bool fixed, bool allow_unstable)
      : s(box(), fluid_domain(), {dx, (tau - 0.5) / 3 * dx * dx / nu, 1000}, C(tau)) {
    s.settings.allow_unstable_coupling = allow_unstable;
    dem::Material<double> m;
    m.density = 2500;
    m.stiffness = 1e-3;
    const int mat = s.dem().add_material(m);
    const double c = kBox * dx / 2;
    s.dem().add_particle(Vec<double, 3>(c, c, c), Vec<double, 3>::Zero(), 3 * dx, mat);
    if (fixed) s.dem().particles.fix(0);
    s.initialize();
  }
  static dem::Domain<double, 3> box() { return lbdem_test::periodic_dem_box(kBox, dx); }
  static lbm::Domain<3> fluid_domain() { return lbdem_test::periodic_fluid_domain(kBox); }
};

template <class C>
std::string refusal(double tau, bool fixed, bool allow_unstable = false) {
  try {
    Sphere<C> sp(tau, fixed, allow_unstable);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BounceBackRegime, MovingParticlesBelowTheMeasuredTauAreRefused) {
  const std::string why = refusal<Bgk>(0.55, false);
  EXPECT_NE(why.find("needs tau >= 0.6"), std::string::npos) << why;
  EXPECT_NE(why.find("tau = 0.55"), std::string::npos) << why;
  EXPECT_NE(refusal<Mrt>(0.58, false).find("needs tau >= 0.6"), std::string::npos);
  EXPECT_EQ(refusal<Bgk>(0.6, false), "");
  EXPECT_EQ(refusal<Mrt>(0.8, false), "");
}

TEST(BounceBackRegime, TrtWithMovingParticlesIsRefused) {
  const std::string why = refusal<Trt>(0.8, false);
  EXPECT_NE(why.find("TRT operator diverged"), std::string::npos) << why;
}

TEST(BounceBackRegime, FixedParticlesOrAnExplicitRequestRunAnyTau) {
  EXPECT_EQ(refusal<Bgk>(0.52, true), "");
  EXPECT_EQ(refusal<Trt>(0.52, true), "");
  EXPECT_EQ(refusal<Bgk>(0.52, false, /*allow_unstable=*/true), "");
}

// A run whose particle state turns non-finite stops with the step and the particle, before the
// coupling maps it (StabilityError, not the scheme's InputError about its input).
TEST(BounceBackRegime, NonFiniteParticleStopsTheRunWithItsStepAndParticle) {
  Sphere<Bgk> sp(0.8, false, false);
  sp.s.run(3);
  sp.s.dem().particles.v[0][0] = std::numeric_limits<double>::quiet_NaN();
  try {
    sp.s.step();
    FAIL() << "a NaN velocity was mapped";
  } catch (const StabilityError& e) {
    EXPECT_EQ(e.step(), 3);
    EXPECT_EQ(e.place(), "particle 0");
    EXPECT_NE(e.cause().find("non-finite"), std::string::npos) << e.what();
  }
}

}  // namespace
