#pragma once
// A normal contact law defined outside lbdem, in one file: a linear spring whose stiffness
// scales with the contact's size, k_n = 2 κ R* (κ in Pa), so that small grains are softer than
// large ones (for a like pair of radius R, k_n = κ R). F = k_n δ, energy k_n δ²/2; undamped, a
// head-on impact is the oscillator m* x'' + k_n x = 0: contact time π/ω, ω = √(2 κ R*/m*).
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"
#include "lbdem/dem/time_step.hpp"

namespace extension {

namespace dem = lbdem::dem;
using lbdem::Real;

struct RadiusScaledSpring {
  static constexpr const char* name = "radius_scaled_spring";
  static constexpr double exponent = 1;

  template <Real T>
  struct params {
    T modulus = T(0);  ///< κ (Pa): k_n = 2 κ R*
  };
  template <Real T>
  struct pair {
    T kappa = 0;
  };
  template <Real T>
  static void check(const params<T>& p, int id) {
    lbdem::require(p.modulus > 0 && std::isfinite(p.modulus), "material ", id,
                   ": modulus = ", p.modulus, " must be finite and > 0 for RadiusScaledSpring");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {std::sqrt(a.modulus * b.modulus)};
  }
  template <Real T>
  static dem::NormalForce<T> force(const pair<T>& p, T delta, T r_eff) {
    const T k = 2 * p.kappa * r_eff;
    return {k * delta, k};
  }
  template <Real T>
  static T energy(const pair<T>& p, T delta, T r_eff) {
    return p.kappa * r_eff * delta * delta;
  }
  template <class Damping, Real T>
  static dem::StepLimit<T> step_limit(const pair<T>& p, const params<T>&,
                                      const dem::slot_pair_t<Damping, T>& damping,
                                      const dem::StepScale<T>& s) {
    const T k = 2 * p.kappa * s.r_eff;
    const T zeta = Damping::damping_ratio(damping, k, s.m_eff);
    dem::StepLimit<T> lim;
    lim.contact_time = dem::hooke_contact_time(k, zeta, s.m_eff);
    lim.stable_step = dem::hooke_stable_step(k, zeta, s.m_eff);
    lim.advised_step = lim.contact_time / 20;
    lim.rule = "t_c/20", lim.resolution = "20 steps";
    lim.detail = lbdem::message("k_n = ", k, ", m_eff = ", s.m_eff);
    return lim;
  }
};

}  // namespace extension
