// solver/cg_views.hpp: coarse graining a dem::System through views of its own arrays must give
// what the snapshot route gives (forces summed, branch vectors flipped to cg's x - c, written as
// CSV and read back, as the collapse driver's --snapshot-every output does) — to round-off, in
// 2D and in a 3D slab periodic across y (contacts across the boundary carry minimum-image
// branches), with wall contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "lbdem/cg.hpp"
#include "lbdem/cg/snapshot.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/solver/cg_views.hpp"

namespace {

namespace cg = lbdem::cg;
namespace dem = lbdem::dem;
namespace fs = std::filesystem;
using lbdem::index_t;

/// The snapshot route, written independently of the adapter.
template <class Sys>
cg::Snapshot<Sys::D> snapshot_of(const Sys& s) {
  constexpr int D = Sys::D;
  cg::Snapshot<D> snap;
  const auto& p = s.particles;
  for (int a = 0; a < D; ++a) snap.x[a] = p.x[std::size_t(a)], snap.v[a] = p.v[std::size_t(a)];
  snap.r = p.radius, snap.m = p.mass;
  dem::ContactView<double, D> cv;
  s.export_contacts(cv);
  snap.has_branches = true;
  for (index_t k = 0; k < cv.size(); ++k) {
    const auto u = std::size_t(k);
    snap.ci.push_back(cv.i[u]), snap.cj.push_back(cv.j[u]);
    for (int a = 0; a < D; ++a) {
      snap.cp[a].push_back(cv.point[u][a]);
      snap.f[a].push_back(cv.f_normal[u][a] + cv.f_tangential[u][a]);
      snap.bi[a].push_back(-cv.branch_i[u][a]);
      snap.bj[a].push_back(-cv.branch_j[u][a]);
    }
  }
  return snap;
}

/// A lattice fill dropped onto a floor between end walls under gravity for a while (moving, with
/// many contacts). Stiffness per unit thickness in 2D, so that impacts stay below the guard.
template <int D>
auto falling_fill(const lbdem::Vec<double, D>& hi, const std::array<bool, D>& periodic) {
  using V = lbdem::Vec<double, D>;
  dem::Domain<double, D> d;
  d.lo = V::Zero(), d.hi = hi, d.periodic = periodic;
  dem::System<dem::Model<double, D, dem::PaperLaw>> s(d);
  auto m = dem::Material<double>{};
  m.stiffness = D == 2 ? 1e7 : 1e5, m.density = 2500, m.restitution = 0.3, m.friction = 0.5;
  m.tangential_damping_ratio = 1.0;
  const int id = s.add_material(m);
  dem::Wall<double, D> floor;
  floor.normal = V::Unit(D - 1), floor.material = id;
  s.add_wall(floor);
  if (!periodic[0]) {
    dem::Wall<double, D> back, end;
    back.normal = V::Unit(0), back.material = id;
    end.point = hi[0] * V::Unit(0), end.normal = -V::Unit(0), end.material = id;
    s.add_wall(back);
    s.add_wall(end);
  }
  dem::LatticeFill<double, D> f;
  f.lo = V::Zero(), f.hi = hi;
  f.hi[D - 1] = 0.5 * hi[D - 1];
  f.radius = 0.005, f.polydispersity = 0.2, f.spacing = 1.02, f.jitter = 0.5, f.material = id;
  dem::fill_lattice(s, f);
  s.gravity = -9.81 * V::Unit(D - 1);
  s.settings.warn_small_step = false;
  const double dt = s.step_limits().contact_time / 25;
  s.run(dt, static_cast<long>(0.25 / dt));  // 0.25 s: fallen, packed, still moving
  return s;
}

template <int D, class Coords, class Sys>
void expect_same_fields(const Sys& s, const cg::Point<D>& lo, const cg::Point<D>& hi,
                        unsigned periodic, const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("lbdem_cg_views_" + name);
  fs::create_directories(dir);
  cg::write_snapshot(snapshot_of(s), (dir / "p.csv").string(), (dir / "c.csv").string());
  const auto back = cg::read_snapshot<D>((dir / "p.csv").string(), (dir / "c.csv").string());
  cg::CoarseGrain<double, D, Coords, cg::Box, cg::RheologyFields> engine(lo, hi, 0.015, cg::Box{},
                                                                         {.eta_f = 1e-3});
  engine.set_periodic(periodic);
  lbdem::solver::CgViews<double, D> views;
  views.update(s);
  ASSERT_GT(views.contacts.n, s.particles.size()) << name << ": too few contacts to test";
  const auto a = engine.compute(views.particles, views.contacts);
  const auto b = engine.compute(back.particle_view(), back.contact_view());
  ASSERT_EQ(a.names, b.names);
  double scale = 0;
  for (index_t i = 0; i < a.n; ++i) scale = std::max(scale, std::abs(a("P", i)));
  ASSERT_GT(scale, 0) << name;
  for (index_t k = 0; k < a.columns(); ++k)
    for (index_t i = 0; i < a.n; ++i) {
      ASSERT_EQ(a.defined(k, i), b.defined(k, i)) << name << " " << a.names[k] << " rve " << i;
      const double ref = std::abs(b.at(k, i));
      EXPECT_NEAR(a.at(k, i), b.at(k, i), 1e-12 * (ref + (a.names[k][0] == 's' ? scale : 0)))
          << name << " " << a.names[k] << " rve " << i;
    }
  // Compression is positive: the pile's pressure is > 0 where it is occupied and loaded.
  index_t loaded = 0;
  for (index_t i = 0; i < a.n; ++i) loaded += a("P", i) > 0 ? 1 : 0;
  EXPECT_GT(loaded, a.n / 4) << name;
  fs::remove_all(dir);
}

TEST(CgViews, DiskPileThroughTheAdapterEqualsTheSnapshotRoute) {
  const auto s = falling_fill<2>({0.2, 0.2}, {true, false});
  expect_same_fields<2, cg::XY2>(s, {0, 0}, {0.2, 0.105}, 0b01, "2d");
}

TEST(CgViews, PeriodicSlabOfSpheresThroughTheAdapterEqualsTheSnapshotRoute) {
  const auto s = falling_fill<3>({0.12, 0.04, 0.2}, {false, true, false});
  expect_same_fields<3, cg::XZ>(s, {0, 0, 0}, {0.12, 0.04, 0.105}, 0b010, "3d");
  // One-off form, moved out of the function: still points at live storage.
  const auto v = lbdem::solver::cg_views(s);
  EXPECT_EQ(v.contacts.n, v.records.size());
  EXPECT_EQ(v.contacts.force.c[0].p, &v.records.f_normal[0][0]);
  EXPECT_TRUE(v.contacts.branch_to_contact);
}

}  // namespace
