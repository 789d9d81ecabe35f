#pragma once
// Damping slot: the dashpot η_n = m* γ_n of LAMMPS `pair gran/hooke/history` (and `damping
// mass_velocity` of `pair granular`): F_d = −m* γ_n v_n, γ_n in 1/time.
//   parameters  gamma_n γ_n ≥ 0 (1/s)
//   mixing      geometric mean (LAMMPS pair granular's rule; gran/* styles have one value)
//   with Hooke  ζ = γ_n m* / (2 √(k m*)) = γ_n / (2 ω0): t_c = π / √(k/m* − γ_n²/4),
//               e = exp(−γ_n t_c / 2)
#include <cmath>

#include "lbdem/dem/contact/gamma_n_parameter.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

struct MassVelocityDamping : detail::GammaNParameter {  // γ_n in 1/s
  static constexpr const char* name = "mass_velocity";

  template <Real T, int D>
  static T coefficient(const pair<T>& p, const NormalForce<T>&, const ContactKinematics<T, D>& c) {
    return c.m_eff * p.gamma_n;
  }
  template <Real T>
  static T damping_ratio(const pair<T>& p, T k, T m_eff) {
    return p.gamma_n * m_eff / (2 * std::sqrt(k * m_eff));
  }
};

}  // namespace lbdem::dem
