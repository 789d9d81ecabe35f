#pragma once
// The shadow-energy correction of ShadowOnsetVerlet and ShadowCorrectedVerlet (integrator.hpp):
// each contact's energy defect of a step, recorded in the force pass, and the normal impulses
// that remove it after the step's last half kick. Elastic normal forces only: the law's damping
// slot must be NoDamping; ShadowOnsetVerlet needs a linear spring (its error sits in the kink).
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/system_state.hpp"

namespace lbdem::dem::detail {

template <class M>
struct ShadowCorrection {
  using State = SystemState<M>;
  using T = typename State::T;
  static constexpr int D = State::D;
  using Law = typename State::Law;
  using Integrator = typename State::Integrator;
  using vec = typename State::vec;

  static_assert(!State::shadow || std::same_as<typename Law::damping, NoDamping>,
                "lbdem::dem::ShadowCorrectedVerlet / ShadowOnsetVerlet correct the energy of "
                "elastic contacts: the damping slot must be NoDamping (with a dashpot the energy "
                "is not conserved anyway; use dem::VelocityVerlet)");
  static_assert(!State::shadow || Integrator::every_contact_step || Law::normal::exponent == 1,
                "lbdem::dem::ShadowOnsetVerlet removes a linear spring's kink at onset and exit; "
                "a Hertz contact's energy error is spread over the whole contact: use "
                "dem::ShadowCorrectedVerlet");

  /// The elastic normal force on body i (along +n) and the stored energy at overlap delta.
  static T elastic(const PairOf<Law, T>& p, T delta, T r_eff, T& fn) {
    if (!(delta > 0)) return fn = T(0);
    fn = Law::normal::force(p.normal, delta, r_eff).force;
    return Law::normal::energy(p.normal, delta, r_eff);
  }
  /// Pair (i, j) at separation r' = dx (x_i − x_j) now, r = r' − Δt (v_i − v_j)_{n+1/2} at the
  /// last step (exact: the drift is x += Δt v_{n+1/2}). Velocity Verlet changes the shadow
  /// energy H~ = T + V − Δt²/8 Σ |F_i|²/m_i by exactly the trapezoid-rule error of each
  /// contact's work, e = V(r') − V(r) + ½ (r' − r)·(f(r) + f(r')); de = −e. Onset/exit only:
  /// the radial (1D) error V(δ') − V(δ) − ½ (δ' − δ)(f(δ) + f(δ')) = ½ k δ δ' for Hooke, whose
  /// interior steps then sum to ~0 over a binary collision (the vector form's would not).
  static void pair_event(State& s, const PassArrays<M> a, std::size_t si, std::size_t sj,
                         const vec& dx, const PairOf<Law, T>& p, T r_eff, T dt) {
    vec dv;
    for (int d = 0; d < D; ++d) dv[d] = a.v[std::size_t(d)][si] - a.v[std::size_t(d)][sj];
    const T rs = a.radius[si] + a.radius[sj];
    const vec r0 = dx - dt * dv;
    const T d1 = dx.norm(), d0 = r0.norm();
    T f0, f1;
    const T v0 = elastic(p, rs - d0, r_eff, f0), v1 = elastic(p, rs - d1, r_eff, f1);
    T e;
    if constexpr (Integrator::every_contact_step)
      e = v1 - v0 + T(0.5) * dt * dv.dot(f0 / d0 * r0 + f1 / d1 * dx);
    else
      e = v1 - v0 + T(0.5) * (d1 - d0) * (f0 + f1);
    if (e != T(0)) s.shadow_events_.push_back({index_t(si), index_t(sj), -1, -e});
  }
  /// Particle i and wall w (its own frame, infinite mass): dist_n = dist_{n+1} − Δt u_{n+1/2}.
  static void wall_event(State& s, std::size_t si, std::size_t w, T delta, T dt) {
    const auto& wl = s.walls_[w];
    const T u = (s.particles.velocity(index_t(si)) - wl.velocity).dot(wl.normal);
    const auto& p = s.materials_.pair(s.particles.material[si], wl.material);
    const T r = s.particles.radius[si];
    T f0, f1;
    const T v0 = elastic(p, delta + dt * u, r, f0), v1 = elastic(p, delta, r, f1);
    const T e = v1 - v0 + T(0.5) * dt * u * (f0 + f1);
    if (e != T(0)) s.shadow_events_.push_back({index_t(si), -1, int(w), -e});
  }
  /// After the step's last half kick: each event's impulse J n on i (−J n on j), n along the
  /// line of centres now (or the wall normal), changes the relative kinetic energy ½ m* u²,
  /// u = (v_i − v_j)·n, by exactly de, in pass order, each seeing the velocities left by the
  /// one before. A removal larger than ½ m* u² (u ≈ 0 at the turning point of a contact) stops
  /// the normal motion and carries the rest to the next step, when u has grown again.
  static void apply(State& s) {
    auto& particles = s.particles;
    s.shadow_carry_.clear();
    for (const auto& e : s.shadow_events_) {
      const auto si = std::size_t(e.i), sj = std::size_t(e.j);
      const bool pair = e.wall < 0;
      const T inv_i = particles.inv_mass[si], inv_j = pair ? particles.inv_mass[sj] : T(0);
      vec n, vj;
      if (pair) {
        n = s.separation(e.i, e.j).normalized();
        vj = particles.velocity(e.j);
      } else {
        n = s.walls_[std::size_t(e.wall)].normal;
        vj = s.walls_[std::size_t(e.wall)].velocity;
      }
      const T u = (particles.velocity(e.i) - vj).dot(n), inv = inv_i + inv_j;
      const T u2 = u * u + 2 * e.de * inv;
      if (u2 < 0) s.shadow_carry_.push_back({e.i, e.j, e.wall, u2 / (2 * inv)});
      const T J = (std::copysign(std::sqrt(std::max(u2, T(0))), u) - u) / inv;
      for (int d = 0; d < D; ++d) {
        particles.v[std::size_t(d)][si] += J * inv_i * n[d];
        if (pair) particles.v[std::size_t(d)][sj] -= J * inv_j * n[d];
      }
    }
    s.shadow_events_.swap(s.shadow_carry_);
  }
};

}  // namespace lbdem::dem::detail
