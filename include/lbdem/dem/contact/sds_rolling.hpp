#pragma once
// Rolling slot: a spring-dashpot-slider on the rolling displacement (LAMMPS `rolling sds`,
// Luding 2008), scaled on the normal slot: ξ̇ = v_roll = R* (ω_i − ω_j) × n,
//   f_r = −k_r ξ − γ_r v_roll,  k_r = (k_r/k_n) k,  γ_r = (γ_r/γ_n) η_n,  |f_r| ≤ μ_r max(F_n, 0),
// torque R* n × f_r on i and its opposite on j (a couple: no force). ξ is rotated into the
// tangent plane and reset on slip as the tangential spring.
//   parameters  friction μ_r ≥ 0, stiffness_ratio k_r/k_n ≥ 0, damping_ratio γ_r/γ_n ≥ 0
//   mixing      geometric mean of each
#include <algorithm>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

struct SDSRolling {
  static constexpr const char* name = "sds";

  template <Real T>
  struct params {
    T friction = T(0);         ///< μ_r (dimensionless)
    T stiffness_ratio = T(0);  ///< k_r / k_n
    T damping_ratio = T(0);    ///< γ_r / γ_n
  };
  template <Real T>
  struct pair {
    T mu_roll = 0, kr_ratio = 0, gr_ratio = 0;
  };
  template <Real T, int D>
  using history = Vec<T, D>;

  template <Real T>
  static params<T> from(const Material<T>& m) {
    return {m.rolling_friction, m.rolling_stiffness_ratio, m.rolling_damping_ratio};
  }
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.friction >= 0 && p.stiffness_ratio >= 0 && p.damping_ratio >= 0, "material ", id,
            ": rolling parameters must be >= 0 (got mu_r = ", p.friction,
            ", k_r/k_n = ", p.stiffness_ratio, ", g_r/g_n = ", p.damping_ratio, ")");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {detail::geometric_mean(a.friction, b.friction),
            detail::geometric_mean(a.stiffness_ratio, b.stiffness_ratio),
            detail::geometric_mean(a.damping_ratio, b.damping_ratio)};
  }

  template <Real T, int D>
  static Ang<T, D> torque(const pair<T>& p, const NormalContact<T>& nc,
                          const ContactKinematics<T, D>& c, Vec<T, D>& h) {
    const Vec<T, D> u = c.r_eff * cross<T, D>(c.w_rel, c.n);
    detail::rotate_into_plane(h, c.n);
    const Vec<T, D> fr =
        detail::spring_slider(h, u, p.kr_ratio * nc.stiffness, p.gr_ratio * nc.damping,
                              p.mu_roll * std::max(nc.force, T(0)), c.dt);
    return c.r_eff * cross<T, D>(c.n, fr);
  }
};

}  // namespace lbdem::dem
