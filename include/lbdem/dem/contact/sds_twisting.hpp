#pragma once
// Twisting slot: a spring-dashpot-slider on the twist angle about the normal (LAMMPS `twisting
// sds`, Marshall 2009): Ω = (ω_i − ω_j)·n, ξ += Ω Δt,
//   τ = −k_tw ξ − γ_tw Ω,  |τ| ≤ μ_tw max(F_n, 0),  couple τ n on i and −τ n on j;
// on slip ξ is reset to hold exactly the capped torque. In 2D the spins are normal to the plane
// and n lies in it, so Ω = 0: no twisting.
//   parameters  stiffness k_tw ≥ 0 (N m/rad), damping γ_tw ≥ 0 (N m s/rad), friction μ_tw ≥ 0 (m)
//   mixing      geometric mean of each
#include <algorithm>
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

struct SDSTwisting {
  static constexpr const char* name = "sds";

  template <Real T>
  struct params {
    T stiffness = T(0);  ///< k_tw (N m/rad)
    T damping = T(0);    ///< γ_tw (N m s/rad)
    T friction = T(0);   ///< μ_tw (m): the largest twisting torque per unit normal force
  };
  template <Real T>
  struct pair {
    T k = 0, gamma = 0, mu = 0;
  };
  template <Real T, int D>
  using history = T;  ///< twist angle ξ

  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.stiffness >= 0 && p.damping >= 0 && p.friction >= 0, "material ", id,
            ": twisting parameters must be >= 0 (got k_tw = ", p.stiffness,
            ", gamma_tw = ", p.damping, ", mu_tw = ", p.friction, ")");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {detail::geometric_mean(a.stiffness, b.stiffness),
            detail::geometric_mean(a.damping, b.damping),
            detail::geometric_mean(a.friction, b.friction)};
  }

  template <Real T, int D>
  static Ang<T, D> torque(const pair<T>& p, const NormalContact<T>& nc,
                          const ContactKinematics<T, D>& c, T& xi) {
    if constexpr (D == 2) {
      return Ang<T, D>::Zero();
    } else {
      const T omega = c.w_rel.dot(c.n);
      xi += omega * c.dt;
      T tau = -p.k * xi - p.gamma * omega;
      const T cap = p.mu * std::max(nc.force, T(0));
      if (std::abs(tau) > cap) {
        tau = std::copysign(cap, tau);
        if (p.k > T(0)) xi = -(tau + p.gamma * omega) / p.k;
      }
      return tau * c.n;
    }
  }
};

}  // namespace lbdem::dem
