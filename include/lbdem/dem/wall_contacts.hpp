#pragma once
// Particle–wall contacts: a wall is a plane of infinite mass and radius moving with its velocity
// (wall.hpp); a gate is a wall with an edge, acting only above it. Each (particle, wall) has one
// slot of contact state (touching flag, last force, the law's histories).
#include <cstddef>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_history.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/shadow_correction.hpp"
#include "lbdem/dem/system_state.hpp"
#include "lbdem/dem/vector_ops.hpp"

namespace lbdem::dem::detail {

template <class M>
struct WallContacts {
  using State = SystemState<M>;
  using T = typename State::T;
  static constexpr int D = State::D;
  using Law = typename State::Law;
  using Integrator = typename State::Integrator;
  using vec = typename State::vec;
  using ang = typename State::ang;

  static void end_contact(State& s, std::size_t slot) {
    s.wall_touching_[slot] = 0;
    s.wall_force_[slot].setZero();
    s.wall_hist_.clear(slot);
  }

  /// Contact of particle i (at x, signed distance dist to the wall plane, |dist| < R_i) with
  /// wall w; adds its force and torque to F and Tq.
  static void contact(State& s, index_t i, std::size_t w, const vec& x, T dist, T dt, vec& F,
                      ang& Tq) {
    const auto& particles = s.particles;
    const auto si = std::size_t(i);
    const std::size_t slot = si * s.walls_.size() + w;
    const auto& wl = s.walls_[w];
    if (wl.bounded() && (x - dist * wl.normal - wl.point).dot(wl.edge) < 0) {
      if (s.wall_touching_[slot]) end_contact(s, slot);
      return;
    }
    [[maybe_unused]] bool onset = false;
    if constexpr (State::shadow) onset = !s.wall_touching_[slot];
    s.wall_touching_[slot] = 1;
    ContactKinematics<T, D> c;
    c.n = wl.normal;
    c.delta = particles.radius[si] - dist;
    c.r_eff = particles.radius[si];
    c.m_eff = particles.mass[si];
    const ang wi = particles.omega(i);
    // lever arm: the distance to the plane, or the full radius (LeverArm::radius)
    const T arm = Law::lever_arm == LeverArm::radius ? c.r_eff : dist;
    c.v_rel = particles.velocity(i) - wl.velocity - cross<T, D>(ang(arm * wi), c.n);
    c.w_rel = wi;
    c.dt = dt;
    const auto res = Law::evaluate(s.materials_.pair(particles.material[si], wl.material), c,
                                   history_at(s.wall_hist_.tangential.data(), slot),
                                   history_at(s.wall_hist_.rolling.data(), slot),
                                   history_at(s.wall_hist_.twisting.data(), slot));
    if constexpr (State::shadow)
      if (Integrator::every_contact_step || onset)
        ShadowCorrection<M>::wall_event(s, si, w, c.delta, dt);
    const vec f = res.fn * c.n + res.ft;
    s.wall_force_[slot] = f;
    F += f;
    Tq += -arm * cross<T, D>(c.n, res.ft) + res.couple;
  }
};

}  // namespace lbdem::dem::detail
