#pragma once
// Damping slot: the viscoelastic dashpot η_n = 2 ζ √(k m*) of a prescribed restitution e,
// ζ = −ln e / √(π² + ln² e) (Schwager & Pöschel 2007; LAMMPS `coeff_restitution` for Hooke).
// With Hooke (k = k_n) it gives e and t_c exactly; with Hertz (k = dF/dδ) only approximately
// (use TsujiDamping there).
//   parameters  restitution e ∈ (0, 1]; damping_ratio ζ ∈ [0, 1), used instead of e if ≥ 0
//   mixing      e: geometric mean; ζ: geometric mean if both materials give one, else from e
#include <cmath>
#include <numbers>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

/// Damping ratio ζ of a linear spring-dashpot with restitution e (exact).
template <Real T>
T damping_ratio_from_restitution(T e) {
  const T l = std::log(e);
  return -l / std::sqrt(std::numbers::pi_v<T> * std::numbers::pi_v<T> + l * l);
}

struct RestitutionDamping {
  static constexpr const char* name = "restitution";

  template <Real T>
  struct params {
    T restitution = T(0.5);   ///< e ∈ (0, 1]
    T damping_ratio = T(-1);  ///< ζ ∈ [0, 1) if ≥ 0, used instead of e
  };
  template <Real T>
  struct pair {
    T restitution = 1;
    T zeta = 0;
  };
  template <Real T>
  static params<T> from(const Material<T>& m) {
    return {m.restitution, m.damping_ratio};
  }
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.restitution > 0 && p.restitution <= 1, "material ", id,
            ": restitution = ", p.restitution, " must be in (0, 1]");
    require(
        p.damping_ratio < 1, "material ", id, ": damping_ratio = ", p.damping_ratio,
        " makes the contact overdamped; allowed range [0, 1) (negative: derive from restitution)");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    pair<T> p;
    p.restitution = std::sqrt(a.restitution * b.restitution);
    if (a.damping_ratio >= 0 && b.damping_ratio >= 0)
      p.zeta = std::sqrt(a.damping_ratio * b.damping_ratio);
    else
      p.zeta = damping_ratio_from_restitution(p.restitution);
    return p;
  }

  template <Real T, int D>
  static T coefficient(const pair<T>& p, const NormalForce<T>& f,
                       const ContactKinematics<T, D>& c) {
    return 2 * p.zeta * std::sqrt(f.stiffness * c.m_eff);
  }
  template <Real T>
  static T damping_ratio(const pair<T>& p, T, T) {
    return p.zeta;
  }
};

}  // namespace lbdem::dem
