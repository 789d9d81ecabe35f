#pragma once
// Normal slot: Hertz F = 4/3 E* √R* δ^{3/2}, contact stiffness dF/dδ = 2 E* √(R* δ) (Johnson
// 1985; LAMMPS `hertz/material`).
//   parameters  youngs_modulus E (Pa, > 0; +inf for a rigid body), poisson_ratio ν ∈ (−1, 0.5]
//   mixing      1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2 (a rigid body's term vanishes)
//   step limit  the Rayleigh time T_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = E / (2 (1 + ν)),
//               of the smallest grain of the first material, taken as the stable limit;
//               advised Δt ≤ T_R / 5
#include <cmath>
#include <limits>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"
#include "lbdem/dem/time_step.hpp"

namespace lbdem::dem {

struct Hertz {
  static constexpr const char* name = "hertz";
  static constexpr double exponent = 1.5;

  template <Real T>
  struct params {
    T youngs_modulus = T(0);  ///< E (Pa); +inf for a rigid body
    T poisson_ratio = T(0.3);
  };
  template <Real T>
  struct pair {
    T e_star = 0;  ///< effective modulus E*
  };
  template <Real T>
  static params<T> from(const Material<T>& m) {
    return {m.youngs_modulus, m.poisson_ratio};
  }
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.youngs_modulus > 0, "material ", id, ": youngs_modulus = ", p.youngs_modulus,
            " must be > 0 (or +inf for a rigid body) for the Hertz normal law");
    require(p.poisson_ratio > -1 && p.poisson_ratio <= T(0.5), "material ", id,
            ": poisson_ratio = ", p.poisson_ratio, " must be in (-1, 0.5]");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    const auto compliance = [](const params<T>& m) {
      return m.youngs_modulus > 0 ? (1 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus
                                  : std::numeric_limits<T>::infinity();
    };
    return {T(1) / (compliance(a) + compliance(b))};
  }

  template <Real T>
  static NormalForce<T> force(const pair<T>& p, T delta, T r_eff) {
    const T a = std::sqrt(r_eff * delta);
    return {T(4) / T(3) * p.e_star * a * delta, 2 * p.e_star * a};
  }
  template <Real T>
  static T energy(const pair<T>& p, T delta, T r_eff) {
    return T(8) / T(15) * p.e_star * std::sqrt(r_eff * delta) * delta * delta;
  }

  template <class Damping, Real T>
  static StepLimit<T> step_limit(const pair<T>&, const params<T>& own,
                                 const slot_pair_t<Damping, T>&, const StepScale<T>& s) {
    StepLimit<T> lim;
    lim.contact_time = lim.stable_step =
        rayleigh_time(s.radius, s.density, own.youngs_modulus, own.poisson_ratio);
    lim.advised_step = lim.contact_time / 5;
    lim.rule = "T_R/5", lim.resolution = "5 steps per Rayleigh time";
    lim.detail = message("Rayleigh time, R = ", s.radius);
    return lim;
  }
};

}  // namespace lbdem::dem
