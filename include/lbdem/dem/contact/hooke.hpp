#pragma once
// Normal slot: the linear spring F = k_n δ (Cundall & Strack 1979; LAMMPS `hooke`,
// `pair gran/hooke/history`).
//   parameters  stiffness k_n (N/m; 2D N/m per m), > 0
//   mixing      k = 2 k1 k2 / (k1 + k2): two springs of 2k in series, so a like pair keeps k and
//               a rigid (+inf) partner gives 2k
//   step limit  the damped oscillator m* x'' + η x' + k x = 0 with ζ from the damping slot:
//               t_c = π / (ω0 √(1 − ζ²)), ω0 = √(k/m*); velocity Verlet is stable for
//               Δt < 2 (√(1 + ζ²) − ζ) / ω0; advised Δt ≤ t_c / 20
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"
#include "lbdem/dem/time_step.hpp"

namespace lbdem::dem {

struct Hooke {
  static constexpr const char* name = "hooke";
  static constexpr double exponent = 1;

  template <Real T>
  struct params {
    T stiffness = T(0);  ///< k_n (N/m; 2D: N/m per m)
  };
  template <Real T>
  struct pair {
    T kn = 0;
  };
  template <Real T>
  static params<T> from(const Material<T>& m) {
    return {m.stiffness};
  }
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.stiffness > 0, "material ", id, ": stiffness = ", p.stiffness,
            " must be > 0 for the Hooke normal law");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    pair<T> p;
    if (a.stiffness == b.stiffness)
      p.kn = a.stiffness;
    else if (std::isinf(a.stiffness))
      p.kn = 2 * b.stiffness;
    else if (std::isinf(b.stiffness))
      p.kn = 2 * a.stiffness;
    else
      p.kn = 2 * a.stiffness * b.stiffness / (a.stiffness + b.stiffness);
    return p;
  }

  template <Real T>
  static NormalForce<T> force(const pair<T>& p, T delta, T) {
    return {p.kn * delta, p.kn};
  }
  template <Real T>
  static T energy(const pair<T>& p, T delta, T) {
    return T(0.5) * p.kn * delta * delta;
  }

  template <class Damping, Real T>
  static StepLimit<T> step_limit(const pair<T>& p, const params<T>&,
                                 const slot_pair_t<Damping, T>& damping, const StepScale<T>& s) {
    static_assert(
        requires { Damping::damping_ratio(damping, p.kn, s.m_eff); },
        "lbdem::dem::Hooke: the contact time of a linear spring needs the damping "
        "slot's damping_ratio(pair, k, m_eff), the ζ of m* x'' + η x' + k x = 0");
    const T zeta = Damping::damping_ratio(damping, p.kn, s.m_eff);
    StepLimit<T> lim;
    lim.contact_time = hooke_contact_time(p.kn, zeta, s.m_eff);
    lim.stable_step = hooke_stable_step(p.kn, zeta, s.m_eff);
    lim.advised_step = lim.contact_time / 20;
    lim.rule = "t_c/20", lim.resolution = "20 steps";
    lim.detail = message("k_n = ", p.kn, ", zeta = ", zeta, ", m_eff = ", s.m_eff);
    return lim;
  }
};

}  // namespace lbdem::dem
