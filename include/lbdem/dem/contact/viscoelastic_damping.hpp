#pragma once
// Damping slot: the dashpot η_n = γ_n a m*, a = √(R* δ), of LAMMPS `pair gran/hertz/history`
// (and `damping viscoelastic` of `pair granular`): F_d = −γ_n √(R* δ) m* v_n, γ_n in
// 1/(time·distance). With a Hertzian spring this is the viscoelastic sphere of Brilliantov et
// al. 1996, whose restitution falls with the impact speed (unlike TsujiDamping's constant e).
//   parameters  gamma_n γ_n ≥ 0 (1/(s m))
//   mixing      geometric mean
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

struct ViscoelasticDamping {
  static constexpr const char* name = "viscoelastic";

  template <Real T>
  struct params {
    T gamma_n = T(0);  ///< γ_n (1/(s m))
  };
  template <Real T>
  struct pair {
    T gamma_n = 0;
  };
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.gamma_n >= 0 && std::isfinite(p.gamma_n), "material ", id, ": gamma_n = ", p.gamma_n,
            " must be finite and >= 0");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {detail::geometric_mean(a.gamma_n, b.gamma_n)};
  }

  template <Real T, int D>
  static T coefficient(const pair<T>& p, const NormalForce<T>&, const ContactKinematics<T, D>& c) {
    return c.m_eff * p.gamma_n * std::sqrt(c.r_eff * c.delta);
  }
};

}  // namespace lbdem::dem
