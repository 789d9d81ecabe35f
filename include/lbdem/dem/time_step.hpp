#pragma once
// Contact times and stable steps for the DEM guards (docs/design.md §6), in the model's real type.
// The formulas live once, in lbdem/units/dem_step.hpp (units::formula); these are the DEM
// module's names for them.
//   Hooke:  t_c = π / (ω0 √(1−ζ²)), ω0 = √(k/m*), ζ the damping ratio; velocity Verlet with a
//           linear dashpot is stable for Δt < 2 (√(1+ζ²) − ζ) / ω0.
//   Hertz:  Rayleigh time T_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = E / (2(1+ν)), taken as the
//           stable limit; the collision time at impact speed v is t_c = 2.94328 δ_max / v with
//           δ_max = (15 m* v² / (16 E* √R*))^{2/5} (Johnson 1985).
#include "lbdem/core/types.hpp"
#include "lbdem/units/dem_step.hpp"

namespace lbdem::dem {

template <Real T>
T hooke_contact_time(T k, T zeta, T m_eff) {
  return units::formula::hooke_contact_time(k, zeta, m_eff);
}
template <Real T>
T hooke_stable_step(T k, T zeta, T m_eff) {
  return units::formula::central_difference_limit(std::sqrt(k / m_eff), zeta);
}
/// Rayleigh time from Young's modulus and Poisson's ratio.
template <Real T>
T rayleigh_time(T radius, T density, T youngs, T poisson) {
  return units::formula::rayleigh_time(radius, density, youngs / (2 * (1 + poisson)), poisson);
}
/// Maximum overlap of an elastic Hertz impact at relative normal speed v.
template <Real T>
T hertz_max_overlap(T m_eff, T r_eff, T e_star, T v) {
  return units::formula::hertz_max_overlap(m_eff, r_eff, e_star, v);
}
/// Duration of an elastic Hertz impact at relative normal speed v.
template <Real T>
T hertz_contact_time(T m_eff, T r_eff, T e_star, T v) {
  return T(units::formula::hertz_collision_factor) * hertz_max_overlap(m_eff, r_eff, e_star, v) / v;
}

}  // namespace lbdem::dem
