#pragma once
// Damping slot: the dashpot η_n = γ_n a m*, a = √(R* δ), of LAMMPS `pair gran/hertz/history`
// (and `damping viscoelastic` of `pair granular`): F_d = −γ_n √(R* δ) m* v_n, γ_n in
// 1/(time·distance). With a Hertzian spring this is the viscoelastic sphere of Brilliantov et
// al. 1996, whose restitution falls with the impact speed (unlike TsujiDamping's constant e).
//   parameters  gamma_n γ_n ≥ 0 (1/(s m))
//   mixing      geometric mean
#include <cmath>

#include "lbdem/dem/contact/gamma_n_parameter.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

struct ViscoelasticDamping : detail::GammaNParameter {  // γ_n in 1/(s m)
  static constexpr const char* name = "viscoelastic";

  template <Real T, int D>
  static T coefficient(const pair<T>& p, const NormalForce<T>&, const ContactKinematics<T, D>& c) {
    return c.m_eff * p.gamma_n * std::sqrt(c.r_eff * c.delta);
  }
};

}  // namespace lbdem::dem
