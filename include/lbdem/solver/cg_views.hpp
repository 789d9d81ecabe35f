#pragma once
// Coarse-graining views of a DEM system, straight from its arrays (no copy, no CSV round trip).
// cg depends on core only and dem knows nothing of cg; this header sits above both.
//
//   solver::CgViews<double, 3> views;        // owns the exported contact records
//   views.update(system);                    // System::export_contacts into the kept storage
//   auto table = engine.compute(views.particles, views.contacts);
//
// or `auto views = solver::cg_views(system);` for a one-off. The particle view points into
// system.particles (SoA), the contact view into the adapter's dem::ContactView: both stay valid
// until the system's particles are added or removed, or the next update(). After the first
// update the storage is reused, so a run that coarse-grains every Δt allocates nothing more
// once the contact count has peaked.
//
// Conventions: dem's force is the force on body i, kept as a normal and a tangential part
// (cg's force and force_extra, which cg adds). dem's branch vectors run from each centre to the
// contact point (c - x, the minimum image on periodic axes); cg's run from the contact point to
// the centres (x - c), so the view sets branch_to_contact and cg flips them. A wall contact has
// j = -1 and branch_j = 0 (cg uses branch_i only).
#include <concepts>

#include "lbdem/cg/snapshot.hpp"
#include "lbdem/cg/view.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_view.hpp"
#include "lbdem/dem/particles.hpp"

namespace lbdem::solver {

/// cg view of dem particles: positions, velocities, radii and masses (fixed grains included).
template <Real T, int D>
cg::ParticleView<T, D> cg_particle_view(const dem::Particles<T, D>& p) {
  cg::ParticleView<T, D> v;
  v.n = p.size();
  for (int a = 0; a < D; ++a) {
    v.x.c[a] = {p.x[static_cast<std::size_t>(a)].data(), 1};
    v.v.c[a] = {p.v[static_cast<std::size_t>(a)].data(), 1};
  }
  v.radius = {p.radius.data(), 1};
  v.mass = {p.mass.data(), 1};
  return v;
}

/// cg view of exported dem contacts (see the header comment for the conventions).
template <Real T, int D>
cg::ContactView<T, D> cg_contact_view(const dem::ContactView<T, D>& c) {
  static_assert(sizeof(Vec<T, D>) == D * sizeof(T),
                "lbdem::solver::cg_contact_view: dem's vectors must be D packed reals, read as "
                "interleaved components");
  using SV = cg::StridedVec<T, D>;
  cg::ContactView<T, D> v;
  v.n = c.size();
  if (v.n == 0) return v;
  v.i = {c.i.data(), 1};
  v.j = {c.j.data(), 1};
  v.point = SV::interleaved(c.point[0].data());
  v.force = SV::interleaved(c.f_normal[0].data());
  v.force_extra = SV::interleaved(c.f_tangential[0].data());
  v.branch_i = SV::interleaved(c.branch_i[0].data());
  v.branch_j = SV::interleaved(c.branch_j[0].data());
  v.branch_to_contact = true;
  return v;
}

/// Both views of one DEM system, with the exported contacts they point into.
template <Real T, int D>
class CgViews {
 public:
  CgViews() = default;
  CgViews(const CgViews&) = delete;  // the views point into this object's storage
  CgViews& operator=(const CgViews&) = delete;
  CgViews(CgViews&& o) noexcept = default;  // vectors keep their buffers: the views stay valid
  CgViews& operator=(CgViews&&) noexcept = default;

  /// Exports the system's contacts and points both views at its current state.
  template <class Sys>
  void update(const Sys& system) {
    static_assert(std::same_as<typename Sys::T, T> && Sys::D == D,
                  "lbdem::solver::CgViews<T, D>::update: the system's real type and dimension "
                  "must be T and D");
    system.export_contacts(records);
    particles = cg_particle_view(system.particles);
    contacts = cg_contact_view(records);
  }

  cg::ParticleView<T, D> particles;
  cg::ContactView<T, D> contacts;
  dem::ContactView<T, D> records;  ///< dem's contact records (the storage the views read)
};

/// The views of `system` now (a one-off; keep a CgViews and call update() in a time loop).
template <class Sys>
CgViews<typename Sys::T, Sys::D> cg_views(const Sys& system) {
  CgViews<typename Sys::T, Sys::D> v;
  v.update(system);
  return v;
}

/// The system's particles and contacts at time t as a cg::Snapshot, the files `lbdem-cg --series`
/// reads (cg::write_snapshot): forces on i, branch vectors from the contact point to the centres
/// (cg's convention, the opposite of dem's), j = −1 for a wall.
template <class Sys>
cg::Snapshot<Sys::D> snapshot_of(const Sys& system, double t) {
  constexpr int D = Sys::D;
  const auto& p = system.particles;
  cg::Snapshot<D> snap;
  snap.t = t;
  for (int a = 0; a < D; ++a) {
    const auto sa = static_cast<std::size_t>(a);
    snap.x[sa].assign(p.x[sa].begin(), p.x[sa].end());
    snap.v[sa].assign(p.v[sa].begin(), p.v[sa].end());
  }
  snap.r.assign(p.radius.begin(), p.radius.end());
  snap.m.assign(p.mass.begin(), p.mass.end());
  dem::ContactView<typename Sys::T, D> cv;
  system.export_contacts(cv);
  snap.has_branches = true;
  for (index_t k = 0; k < cv.size(); ++k) {
    const auto u = static_cast<std::size_t>(k);
    snap.ci.push_back(cv.i[u]), snap.cj.push_back(cv.j[u]);
    for (int a = 0; a < D; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      snap.cp[sa].push_back(double(cv.point[u][a]));
      snap.f[sa].push_back(double(cv.f_normal[u][a] + cv.f_tangential[u][a]));
      snap.bi[sa].push_back(-double(cv.branch_i[u][a]));
      snap.bj[sa].push_back(-double(cv.branch_j[u][a]));
    }
  }
  return snap;
}

}  // namespace lbdem::solver
