#pragma once
// Normal slot: Hertz with a prescribed k_n (LAMMPS `pair gran/hertz/history`, `hertz` of `pair
// granular`): F = k_n a δ, a = √(R* δ); k_n in force/area (pressure), k_n = 4/3 E* for the Hertz
// solution of Hertz (hertz.hpp). Contact stiffness dF/dδ = 3/2 k_n a.
//   parameters  stiffness k_n > 0 (Pa); reference_speed v > 0 (m/s, default 1): the impact speed
//               the contact time is quoted at
//   mixing      k_n geometric mean (LAMMPS pair granular's rule); v the larger
//   step limit  the elastic Hertz impact at v (Johnson 1985): δ_max = (15 m* v² / (16 E*
//   √R*))^{2/5},
//               t_c = 2.94328 δ_max / v; velocity Verlet is stable at the peak stiffness for
//               Δt < 2 / √(k(δ_max)/m*) ≈ 0.496 t_c (times √(1+ζ²) − ζ if the damping slot has a
//               damping ratio); advised Δt ≤ t_c / 20. A faster impact needs a smaller step.
#include <algorithm>
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"
#include "lbdem/dem/time_step.hpp"

namespace lbdem::dem {

struct HertzKn {
  static constexpr const char* name = "hertz_kn";
  static constexpr double exponent = 1.5;

  template <Real T>
  struct params {
    T stiffness = T(0);        ///< k_n (Pa)
    T reference_speed = T(1);  ///< impact speed of the quoted contact time (m/s)
  };
  template <Real T>
  struct pair {
    T kn = 0, reference_speed = 1;
  };
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.stiffness > 0 && std::isfinite(p.stiffness), "material ", id,
            ": stiffness = ", p.stiffness, " must be finite and > 0 for the HertzKn normal law");
    require(p.reference_speed > 0 && std::isfinite(p.reference_speed), "material ", id,
            ": reference_speed = ", p.reference_speed, " must be finite and > 0");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {detail::geometric_mean(a.stiffness, b.stiffness),
            std::max(a.reference_speed, b.reference_speed)};
  }

  template <Real T>
  static NormalForce<T> force(const pair<T>& p, T delta, T r_eff) {
    const T a = std::sqrt(r_eff * delta);
    return {p.kn * delta * a, T(1.5) * p.kn * a};
  }
  template <Real T>
  static T energy(const pair<T>& p, T delta, T r_eff) {
    return T(0.4) * p.kn * std::sqrt(r_eff * delta) * delta * delta;
  }

  template <class Damping, Real T>
  static StepLimit<T> step_limit(const pair<T>& p, const params<T>&,
                                 const slot_pair_t<Damping, T>& damping, const StepScale<T>& s) {
    const T e_star = T(0.75) * p.kn, v = p.reference_speed;
    const T dmax = hertz_max_overlap(s.m_eff, s.r_eff, e_star, v);
    const T k = force(p, dmax, s.r_eff).stiffness;
    T zeta = 0;
    if constexpr (requires { Damping::damping_ratio(damping, k, s.m_eff); })
      zeta = Damping::damping_ratio(damping, k, s.m_eff);
    StepLimit<T> lim;
    lim.contact_time = hertz_contact_time(s.m_eff, s.r_eff, e_star, v);
    lim.stable_step = 2 * (std::sqrt(1 + zeta * zeta) - zeta) / std::sqrt(k / s.m_eff);
    lim.advised_step = lim.contact_time / 20;
    lim.rule = "t_c/20", lim.resolution = "20 steps";
    lim.detail = message("Hertz contact time at ", v, " m/s, k_n = ", p.kn, ", m_eff = ", s.m_eff,
                         ", R_eff = ", s.r_eff);
    return lim;
  }
};

}  // namespace lbdem::dem
