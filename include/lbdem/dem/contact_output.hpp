#pragma once
// What a DEM system reports: energies, wall loads and the active contacts (for coarse-graining,
// contact_view.hpp), from the state left by the last step.
#include <cstddef>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_view.hpp"
#include "lbdem/dem/system_state.hpp"

namespace lbdem::dem::detail {

template <class M>
struct ContactOutput {
  using State = SystemState<M>;
  using T = typename State::T;
  static constexpr int D = State::D;
  using Law = typename State::Law;
  using vec = typename State::vec;

  static T kinetic_energy(const State& s) {
    const auto& p = s.particles;
    T e = 0;
    for (index_t i = 0; i < p.size(); ++i) {
      const auto si = std::size_t(i);
      e += T(0.5) * p.mass[si] * p.velocity(i).squaredNorm() +
           T(0.5) * p.inertia[si] * p.omega(i).squaredNorm();
    }
    return e;
  }
  /// Elastic energy stored in the normal springs (tangential springs not included).
  static T elastic_energy(const State& s) {
    const auto& p = s.particles;
    T e = 0;
    for_each_contact(s, [&](const ContactRecord<T, D>& c) {
      const int mi = p.material[std::size_t(c.i)];
      const int mj =
          c.wall >= 0 ? s.walls_[std::size_t(c.wall)].material : p.material[std::size_t(c.j)];
      const T ri = s.radius(c.i);
      const T reff = c.wall >= 0 ? ri : ri * s.radius(c.j) / (ri + s.radius(c.j));
      e += Law::normal::energy(s.materials_.pair(mi, mj).normal, c.overlap, reff);
    });
    return e;
  }
  /// Potential energy in gravity, −Σ (m − ρ_f V) g·x.
  static T potential_energy(const State& s) {
    T e = 0;
    for (index_t i = 0; i < s.particles.size(); ++i)
      e -= s.effective_mass(i) * s.gravity.dot(s.particles.position(i));
    return e;
  }
  /// Total force exerted by the particles on wall w (minus the sum of its contact forces).
  static vec wall_force(const State& s, int w) {
    vec f = vec::Zero();
    const std::size_t nw = s.walls_.size();
    for (index_t i = 0; i < s.particles.size(); ++i)
      f -= s.wall_force_[std::size_t(i) * nw + std::size_t(w)];
    return f;
  }

  /// Calls f(ContactRecord) for every active contact (pairs first, then walls).
  template <class F>
  static void for_each_contact(const State& s, F&& f) {
    const auto& p = s.particles;
    const auto& list = s.list_;
    const index_t n = p.size();
    if (!s.ready_ && n > 0) return;
    ContactRecord<T, D> r;
    for (index_t i = 0; i < n; ++i) {
      for (index_t k = list.start[std::size_t(i)]; k < list.start[std::size_t(i + 1)]; ++k) {
        const index_t j = list.partner[std::size_t(k)];
        const vec dx = s.separation(i, j);
        const T dist = dx.norm(), rs = s.radius(i) + s.radius(j);
        if (dist >= rs) continue;
        r.i = i, r.j = j, r.wall = -1, r.overlap = rs - dist;
        r.normal = dx / dist;
        const vec fk = s.pair_force_[std::size_t(k)];
        r.f_normal = fk.dot(r.normal) * r.normal;
        r.f_tangential = fk - r.f_normal;
        r.branch_i = -(s.radius(i) - r.overlap / 2) * r.normal;
        r.point = p.position(i) + r.branch_i;
        r.branch_j = r.branch_i + dx;
        f(r);
      }
    }
    const std::size_t nw = s.walls_.size();
    for (index_t i = 0; i < n; ++i) {
      for (std::size_t w = 0; w < nw; ++w) {
        const vec fw = s.wall_force_[std::size_t(i) * nw + w];
        const auto& wl = s.walls_[w];
        const T dist = (p.position(i) - wl.point).dot(wl.normal);
        const T delta = s.radius(i) - dist;
        if (!wl.active || delta <= 0 || fw.squaredNorm() == T(0)) continue;
        r.i = i, r.j = -1, r.wall = int(w), r.overlap = delta, r.normal = wl.normal;
        r.f_normal = fw.dot(wl.normal) * wl.normal;
        r.f_tangential = fw - r.f_normal;
        r.branch_i = -dist * wl.normal;
        r.point = p.position(i) + r.branch_i;
        r.branch_j = vec::Zero();
        f(r);
      }
    }
  }
};

}  // namespace lbdem::dem::detail
