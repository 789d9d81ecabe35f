#pragma once
// The force passes of a DEM step: every listed pair's contact (the law's evaluation), each
// particle's walls, and the closing half kick.
//
// One thread: a single pass over the half list drifts each particle shortly before the first
// row that needs it, adds each pair force to both bodies (Newton's third law) and finishes
// particle i (walls, half kick) as soon as row i is done, so each particle is brought into cache
// about once per step. Several threads: the same sweep on one block of rows per thread, the
// pairs that cross into a later block computed first into per-pair slots; or, when the list's
// index bandwidth is too large for blocks, pair forces into slots and a gather through the
// list and its transpose. All three sum each particle's forces in the same order (the pairs
// where it is the second body, by increasing first body; its own row; its walls), so results do
// not depend on the thread count (bit for bit).
#include <algorithm>
#include <cmath>
#include <cstddef>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_history.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/drift.hpp"
#include "lbdem/dem/shadow_correction.hpp"
#include "lbdem/dem/system_state.hpp"
#include "lbdem/dem/vector_ops.hpp"
#include "lbdem/dem/wall_contacts.hpp"

namespace lbdem::dem::detail {

/// Whether the serial force pass also drifts the particles (just ahead of the rows that need
/// them), or they were drifted before it.
enum class DriftInPass { no, yes };

template <class M>
struct ForcePasses {
  using State = SystemState<M>;
  using Arrays = PassArrays<M>;
  using T = typename State::T;
  static constexpr int D = State::D;
  using Law = typename State::Law;
  using Integrator = typename State::Integrator;
  using vec = typename State::vec;
  using ang = typename State::ang;
  static constexpr bool shadow = State::shadow;

  /// Forces and torques of all contacts added to F, M (which hold gravity and the external
  /// load); then v += kick F/m, ω += kick M/I. With DriftInPass::yes, the serial pass also
  /// applies kick_drift(kick, dt) to each particle just before the first row that needs it.
  static void compute(State& s, T dt, T kick, DriftInPass drift) {
    if (s.serial_forces())
      serial(s, dt, kick, drift);
    else if (4 * s.bandwidth_ * thread_count() < s.particles.size())
      sweep_parallel(s, dt, kick);
    else
      gather_parallel(s, dt, kick);
  }

  /// One pass: row i adds its pair forces to i and (Newton's third law) to j > i; once row i is
  /// done every pair of i has been seen, so its walls and its half kick follow at once. With
  /// DriftInPass::yes, particles are drifted in blocks ahead of the rows (row i reaches at most
  /// i + list bandwidth): the pass touches each particle while it is still in cache.
  /// The row loop repeats the block pass's on purpose: shared through one always-inline helper it
  /// measured 12 % slower on one thread (bed (a), 1570 → 1780 ms), the register allocation of
  /// this loop being what the speed against LIGGGHTS rests on.
  static void serial(State& s, T dt, T kick, DriftInPass drift) {
    const Arrays a = pass_arrays(s);
    const index_t n = s.particles.size();
    index_t drifted = drift == DriftInPass::yes ? 0 : n;
    for (index_t i = 0; i < n; ++i) {
      if (drifted <= std::min(n - 1, i + s.bandwidth_)) {
        const index_t e = std::min(n, i + s.bandwidth_ + 64);
        Drift<M>::template kick_drift_block<false>(s, kick, dt, drifted, e);
        drifted = e;
      }
      const auto si = std::size_t(i);
      vec xi, F;
      ang Tq;
      for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si], F[d] = a.f[std::size_t(d)][si];
      for (int d = 0; d < rot_dim<D>; ++d) Tq[d] = a.t[std::size_t(d)][si];
      const T ri = a.radius[si];
      for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
        const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
        vec dx, fij;
        ang tqi, tqj;
        T r2;
        if (!pair_touches(a, xi, ri, sj, dx, r2)) {
          if constexpr (shadow)
            if (a.touching[sk])
              ShadowCorrection<M>::pair_event(
                  s, a, si, sj, dx, s.materials_.pair(a.material[si], a.material[sj]),
                  a.radius[si] * a.radius[sj] / (a.radius[si] + a.radius[sj]), dt);
          pair_apart(a, sk);
          continue;
        }
        pair_contact(s, a, si, sj, sk, dx, r2, dt, fij, tqi, tqj);
        F += fij;
        Tq += tqi;
        for (int d = 0; d < D; ++d) a.f[std::size_t(d)][sj] -= fij[d];
        for (int d = 0; d < rot_dim<D>; ++d) a.t[std::size_t(d)][sj] += tqj[d];
      }
      finish_particle(s, a, i, xi, dt, kick, F, Tq);
    }
  }

  /// The one-pass sweep on blocks of rows, one block per thread, with the serial sweep's order
  /// of additions: first the pairs that reach into a later block are computed into their slots
  /// (they lie in the last `bandwidth` rows of a block); after a barrier each thread adds, to
  /// the first particles of its block, those slots from earlier blocks (which come first in the
  /// serial order), then sweeps its rows, adding each in-block pair to both bodies and reading
  /// the cross-block pairs of its own rows from their slots.
  static void sweep_parallel(State& s, T dt, T kick) {
    const Arrays as = pass_arrays(s);
    const index_t n = s.particles.size();
#pragma omp parallel
    {
      const Arrays a = as;
#if defined(_OPENMP)
      const index_t nt = omp_get_num_threads(), t = omp_get_thread_num();
#else
      const index_t nt = 1, t = 0;
#endif
      const index_t b = n * t / nt, e = n * (t + 1) / nt;
      // 1. pairs of this block's last rows whose partner lies in a later block
      for (index_t i = std::max(b, e - s.bandwidth_ - 1); i < e; ++i) {
        const auto si = std::size_t(i);
        vec xi;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si];
        const T ri = a.radius[si];
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
          if (index_t(sj) < e) continue;
          vec dx, fij;
          T r2;
          if (pair_touches(a, xi, ri, sj, dx, r2))
            pair_contact(s, a, si, sj, sk, dx, r2, dt, fij, a.ti[sk], a.tj[sk]);
          else
            pair_apart(a, sk);
        }
      }
#pragma omp barrier
      // 2. contributions of earlier blocks, in the serial order (by increasing first body)
      const index_t first_own_pair = a.start[std::size_t(b)];
      for (index_t j = b; j < std::min(e, b + s.bandwidth_ + 1); ++j) {
        const auto sj = std::size_t(j);
        for (index_t q = a.tstart[sj]; q < a.tstart[sj + 1]; ++q) {
          const auto k = std::size_t(a.tpair[std::size_t(q)]);
          if (index_t(k) >= first_own_pair) break;
          if (!a.touching[k]) continue;
          for (int d = 0; d < D; ++d) a.f[std::size_t(d)][sj] -= a.pf[k][d];
          for (int d = 0; d < rot_dim<D>; ++d) a.t[std::size_t(d)][sj] += a.tj[k][d];
        }
      }
      // 3. the sweep over this block's rows
      for (index_t i = b; i < e; ++i) {
        const auto si = std::size_t(i);
        vec xi, F;
        ang Tq;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si], F[d] = a.f[std::size_t(d)][si];
        for (int d = 0; d < rot_dim<D>; ++d) Tq[d] = a.t[std::size_t(d)][si];
        const T ri = a.radius[si];
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
          if (index_t(sj) >= e) {  // computed in step 1
            if (a.touching[sk]) F += a.pf[sk], Tq += a.ti[sk];
            continue;
          }
          vec dx, fij;
          ang tqi, tqj;
          T r2;
          if (!pair_touches(a, xi, ri, sj, dx, r2)) {
            pair_apart(a, sk);
            continue;
          }
          pair_contact(s, a, si, sj, sk, dx, r2, dt, fij, tqi, tqj);
          F += fij;
          Tq += tqi;
          for (int d = 0; d < D; ++d) a.f[std::size_t(d)][sj] -= fij[d];
          for (int d = 0; d < rot_dim<D>; ++d) a.t[std::size_t(d)][sj] += tqj[d];
        }
        finish_particle(s, a, i, xi, dt, kick, F, Tq);
      }
    }
  }

  /// Two passes without write races: pair forces (rows in parallel, one slot per pair), then
  /// each particle gathers its pairs through the list and its transpose.
  static void gather_parallel(State& s, T dt, T kick) {
    const Arrays as = pass_arrays(s);
    const index_t n = s.particles.size();
#pragma omp parallel
    {
      const Arrays a = as;
#pragma omp for schedule(static)
      for (index_t i = 0; i < n; ++i) {
        const auto si = std::size_t(i);
        vec xi;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si];
        const T ri = a.radius[si];
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
          vec dx, fij;
          T r2;
          if (pair_touches(a, xi, ri, sj, dx, r2))
            pair_contact(s, a, si, sj, sk, dx, r2, dt, fij, a.ti[sk], a.tj[sk]);
          else
            pair_apart(a, sk);
        }
      }
#pragma omp for schedule(static)
      for (index_t i = 0; i < n; ++i) {
        const auto si = std::size_t(i);
        vec xi, F;
        ang Tq;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si], F[d] = a.f[std::size_t(d)][si];
        for (int d = 0; d < rot_dim<D>; ++d) Tq[d] = a.t[std::size_t(d)][si];
        for (index_t t = a.tstart[si]; t < a.tstart[si + 1]; ++t) {
          const auto k = std::size_t(a.tpair[t]);
          if (!a.touching[k]) continue;
          F -= a.pf[k];
          Tq += a.tj[k];
        }
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          if (!a.touching[k]) continue;
          F += a.pf[std::size_t(k)];
          Tq += a.ti[std::size_t(k)];
        }
        finish_particle(s, a, i, xi, dt, kick, F, Tq);
      }
    }
  }

  /// Walls of particle i, then stores F, M and applies the half kick.
  static void finish_particle(State& s, const Arrays a, index_t i, const vec& xi, T dt, T kick,
                              vec& F, ang& Tq) {
    const auto si = std::size_t(i);
    const auto nw = std::size_t(s.walls_.size());
    const T ri = a.radius[si];
    for (std::size_t w = 0; w < nw; ++w) {
      const Wall<T, D>& wl = s.walls_[w];
      const T dist = (xi - wl.point).dot(wl.normal);
      // fast path: most particles are far from every wall
      if (wl.active && dist < ri && dist > -ri) {
        WallContacts<M>::contact(s, i, w, xi, dist, dt, F, Tq);
      } else if (s.wall_touching_[si * nw + w]) {
        if constexpr (shadow)  // left through the surface (not through the back of the wall)
          if (wl.active && dist >= ri) ShadowCorrection<M>::wall_event(s, si, w, ri - dist, dt);
        WallContacts<M>::end_contact(s, si * nw + w);
      }
    }
    const T hm = kick * a.inv_m[si], hi = kick * a.inv_i[si];
    for (int d = 0; d < D; ++d) {
      a.f[std::size_t(d)][si] = F[d];
      a.v[std::size_t(d)][si] += hm * F[d];
    }
    for (int d = 0; d < rot_dim<D>; ++d) {
      a.t[std::size_t(d)][si] = Tq[d];
      a.w[std::size_t(d)][si] += hi * Tq[d];
    }
  }

  /// Minimum-image separation x_i − x_j of pair k and whether the two bodies touch (the
  /// distance test every listed pair takes each step; kept small so that it inlines).
  static bool pair_touches(const Arrays a, const vec& xi, T ri, std::size_t sj, vec& dx, T& r2) {
    for (int d = 0; d < D; ++d) {
      const T u = xi[d] - a.x[std::size_t(d)][sj];
      dx[d] = u - a.period[std::size_t(d)] * std::nearbyint(u * a.inv_period[std::size_t(d)]);
    }
    r2 = dx.squaredNorm();
    const T rs = ri + a.radius[sj];
    return r2 < rs * rs;
  }
  /// A listed pair that is apart: if it touched at the last step, forget its force and history.
  static void pair_apart(const Arrays a, std::size_t sk) {
    if (!a.touching[sk]) return;
    a.touching[sk] = 0;
    a.pf[sk].setZero();
    a.ti[sk].setZero(), a.tj[sk].setZero();
    if constexpr (keeps_history<typename Law::tangential, T, D>) clear_history(a.ht[sk]);
    if constexpr (keeps_history<typename Law::rolling, T, D>) clear_history(a.hr[sk]);
    if constexpr (keeps_history<typename Law::twisting, T, D>) clear_history(a.hw[sk]);
  }

  /// Pair k = (i, j) in contact: its force on i (also stored in pf[k]) and the torques on i, j.
  static void pair_contact(State& s, const Arrays a, std::size_t si, std::size_t sj, std::size_t sk,
                           const vec& dx, T r2, T dt, vec& fij, ang& tqi, ang& tqj) {
    [[maybe_unused]] bool onset = false;
    if constexpr (shadow) onset = !a.touching[sk];
    a.touching[sk] = 1;
    const T ri = a.radius[si], rj = a.radius[sj], rs = ri + rj;
    vec vi, vj;
    ang wi, wj;
    for (int d = 0; d < D; ++d) vi[d] = a.v[std::size_t(d)][si], vj[d] = a.v[std::size_t(d)][sj];
    for (int d = 0; d < rot_dim<D>; ++d)
      wi[d] = a.w[std::size_t(d)][si], wj[d] = a.w[std::size_t(d)][sj];
    const T dist = std::sqrt(r2);
    ContactKinematics<T, D> c;
    c.n = dx / dist;
    c.delta = rs - dist;
    // lever arms: the contact point, or the full radii (LeverArm::radius)
    T ai = ri, aj = rj;
    if constexpr (Law::lever_arm == LeverArm::contact_point)
      ai = ri - T(0.5) * c.delta, aj = rj - T(0.5) * c.delta;
    c.r_eff = ri * rj / rs;
    // A fixed body (inverse mass 0) is a wall to its partner: m_eff is the partner's mass.
    const T mi = a.mass[si], mj = a.mass[sj];
    c.m_eff = a.inv_m[si] == T(0) ? mj : a.inv_m[sj] == T(0) ? mi : mi * mj / (mi + mj);
    c.v_rel = vi - vj - cross<T, D>(ang(ai * wi + aj * wj), c.n);
    c.w_rel = wi - wj;
    c.dt = dt;
    const auto& pp = s.materials_.pair(a.material[si], a.material[sj]);
    const auto res =
        Law::evaluate(pp, c, history_at(a.ht, sk), history_at(a.hr, sk), history_at(a.hw, sk));
    if constexpr (shadow)
      if (Integrator::every_contact_step || onset)
        ShadowCorrection<M>::pair_event(s, a, si, sj, dx, pp, c.r_eff, dt);
    fij = res.fn * c.n + res.ft;
    a.pf[sk] = fij;
    const ang tf = cross<T, D>(c.n, res.ft);
    tqi = -ai * tf + res.couple;
    tqj = -aj * tf - res.couple;
  }
};

}  // namespace lbdem::dem::detail
