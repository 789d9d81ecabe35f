// CG of a real contact network: a 2D pile of polydisperse frictional disks settled by lbdem::dem
// (periodic in x, floor wall), read through cg views of dem's own arrays without copies. At rest
// every disk is in force balance, so the vertical force carried through a horizontal plane y is
// the weight of the disks whose centres lie above it (floor contacts included): with the exact
// box kernel and line-integral contact stress, the stress of a slab [y0, y1] must be
//   σ_yy = (g / (h L)) Σ_p m_p |[y0, y1] ∩ (-∞, y_p]|,   σ_xy = 0,
// up to the residual out-of-balance force of the settled state (tolerance 1e-4 of the stress;
// measured 3e-6).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lbdem/cg.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/solver/cg_views.hpp"

namespace {

namespace cg = lbdem::cg;
namespace dem = lbdem::dem;
using lbdem::index_t;
using V2 = lbdem::Vec<double, 2>;

TEST(DemPile, SlabStressEqualsTheWeightOfTheDisksAboveAndShearStressVanishes) {
  const double width = 0.1, g = 9.81;
  dem::Domain<double, 2> d;
  d.lo = V2(0, 0), d.hi = V2(width, 0.3), d.periodic = {true, false};
  dem::System<dem::Model<double, 2, dem::PaperLaw>> s(d);
  auto m = dem::Material<double>{};
  m.stiffness = 1e6, m.density = 2500, m.restitution = 0.3, m.friction = 0.5;
  m.tangential_damping_ratio = 1.0;
  const int id = s.add_material(m);
  dem::Wall<double, 2> floor;
  floor.normal = V2(0, 1), floor.material = id;
  s.add_wall(floor);
  dem::LatticeFill<double, 2> f;
  f.lo = V2(0, 0), f.hi = V2(width, 0.12);
  f.radius = 0.005, f.polydispersity = 0.2, f.spacing = 1.05, f.jitter = 0.5, f.material = id;
  dem::fill_lattice(s, f);
  s.gravity = V2(0, -g);
  s.settings.warn_small_step = false;
  double mgd = 0;
  for (index_t i = 0; i < s.particles.size(); ++i) mgd += s.particles.mass[size_t(i)] * g * 0.01;
  const double dt = s.step_limits().contact_time / 25;
  dem::settle(s, dt, 1e-12 * mgd / double(s.particles.size()), 400000);

  // Through the library's adapter: dem keeps normal and tangential force apart, branches c - x.
  const auto views = lbdem::solver::cg_views(s);
  const auto& pv = views.particles;
  const auto& c = views.contacts;
  const auto& P = s.particles;

  double top = 0;
  for (index_t i = 0; i < P.size(); ++i)
    top = std::max(top, P.x[1][size_t(i)] + P.radius[size_t(i)]);
  const double h = 0.02;  // 2 mean diameters
  const int n = static_cast<int>(std::ceil(top / h));
  cg::CoarseGrain<double, 2, cg::Y2, cg::Box, cg::RheologyFields> engine({0, 0}, {width, n * h}, h);
  engine.set_periodic(0b01);
  const auto t = engine.compute(pv, c);
  double worst = 0, scale = 0;
  for (index_t k = 0; k < t.n; ++k) {
    const double y0 = h * k;
    double w = 0;
    for (index_t i = 0; i < P.size(); ++i) {
      const double y = P.x[1][size_t(i)];
      w += P.mass[size_t(i)] * std::clamp(y - y0, 0.0, h);
    }
    w *= g / (h * width);
    scale = std::max(scale, w);
    worst = std::max(worst, std::abs(t("sc_yy", k) - w));
    EXPECT_NEAR(t("sc_yy", k), w, 1e-4 * t("sc_yy", 0)) << "slab " << k;
    EXPECT_NEAR(t("sc_xy", k), 0.0, 1e-4 * t("sc_yy", 0)) << "slab " << k;
  }
  std::printf("  DEM pile (%lld disks, %lld contacts): max |szz - weight above| / max = %.2e\n",
              static_cast<long long>(P.size()), static_cast<long long>(c.n), worst / scale);
  // The pile is a frictional packing at rest: μ below the friction coefficient, Z_c > 2 inside.
  for (index_t k = 1; k + 2 < t.n; ++k) {
    EXPECT_LT(t("mu", k), 0.5) << k;
    EXPECT_GT(t("Zc", k), 2.0) << k;
  }
}

}  // namespace
