#pragma once
// Contact times and stable steps (DESIGN.md §6).
//   Hooke:  ω0 = √(k/m*), ζ the damping ratio; t_c = π / √(k/m* − (γ/2m*)²) = π / (ω0 √(1−ζ²));
//           velocity Verlet with a linear dashpot is stable for Δt < 2 (√(1+ζ²) − ζ) / ω0.
//   Hertz:  Rayleigh time T_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = E / (2(1+ν)), taken as the
//           stable limit; the collision time at impact speed v is t_c = 2.9432 δ_max / v with
//           δ_max = (15 m* v² / (16 E* √R*))^{2/5} (Johnson 1985).
#include <cmath>
#include <numbers>

#include "lbdem/core/types.hpp"

namespace lbdem::dem {

template <Real T>
T hooke_contact_time(T k, T zeta, T m_eff) {
  return std::numbers::pi_v<T> / (std::sqrt(k / m_eff) * std::sqrt(1 - zeta * zeta));
}
template <Real T>
T hooke_stable_step(T k, T zeta, T m_eff) {
  return 2 * (std::sqrt(1 + zeta * zeta) - zeta) / std::sqrt(k / m_eff);
}
template <Real T>
T rayleigh_time(T radius, T density, T youngs, T poisson) {
  const T g = youngs / (2 * (1 + poisson));
  return std::numbers::pi_v<T> * radius * std::sqrt(density / g) /
         (T(0.1631) * poisson + T(0.8766));
}
/// Maximum overlap of an elastic Hertz impact at relative normal speed v.
template <Real T>
T hertz_max_overlap(T m_eff, T r_eff, T e_star, T v) {
  return std::pow(T(15) * m_eff * v * v / (T(16) * e_star * std::sqrt(r_eff)), T(0.4));
}
template <Real T>
T hertz_contact_time(T m_eff, T r_eff, T e_star, T v) {
  return T(2.9432) * hertz_max_overlap(m_eff, r_eff, e_star, v) / v;
}

}  // namespace lbdem::dem
