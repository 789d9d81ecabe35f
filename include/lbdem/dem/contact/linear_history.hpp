#pragma once
// Tangential slot: a linear spring with history, a dashpot and a Coulomb slider (Cundall & Strack
// 1979; LAMMPS `tangential linear_history`), scaled on the normal slot:
//   k_t = (k_t/k_n) k,  η_t = (γ_t/γ_n) η_n,  |F_t| ≤ μ max(F_n, 0)
// with k and η_n the normal slot's contact stiffness and dashpot. The history is rotated into the
// current tangent plane keeping its length (Luding 2008, eq. 17) before this step's increment;
// on slip it is reset to hold exactly the capped force. A tensile total normal force (a dashpot
// pulling at the end of a contact) carries no friction.
//   parameters  friction μ ≥ 0, stiffness_ratio k_t/k_n ≥ 0 (default 2/7), damping_ratio
//               γ_t/γ_n ≥ 0 (default 0)
//   mixing      geometric mean of each
#include <algorithm>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

struct LinearHistory {
  static constexpr const char* name = "linear_history";

  template <Real T>
  struct params {
    T friction = T(0.5);              ///< Coulomb μ
    T stiffness_ratio = T(2) / T(7);  ///< k_t / k_n
    T damping_ratio = T(0);           ///< γ_t / γ_n
  };
  template <Real T>
  struct pair {
    T friction = 0, kt_ratio = T(2) / T(7), gt_ratio = 0;
  };
  template <Real T, int D>
  using history = Vec<T, D>;

  template <Real T>
  static params<T> from(const Material<T>& m) {
    return {m.friction, m.tangential_stiffness_ratio, m.tangential_damping_ratio};
  }
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.friction >= 0, "material ", id, ": friction = ", p.friction, " must be >= 0");
    require(p.stiffness_ratio >= 0, "material ", id,
            ": tangential_stiffness_ratio = ", p.stiffness_ratio, " must be >= 0");
    require(p.damping_ratio >= 0, "material ", id, ": tangential_damping_ratio = ", p.damping_ratio,
            " must be >= 0");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {detail::geometric_mean(a.friction, b.friction),
            detail::geometric_mean(a.stiffness_ratio, b.stiffness_ratio),
            detail::geometric_mean(a.damping_ratio, b.damping_ratio)};
  }

  template <Real T, int D>
  static Vec<T, D> force(const pair<T>& p, const NormalContact<T>& nc,
                         const ContactKinematics<T, D>& c, Vec<T, D>& h) {
    const Vec<T, D> vt = c.v_rel - nc.vn * c.n;
    detail::rotate_into_plane(h, c.n);
    return detail::spring_slider(h, vt, p.kt_ratio * nc.stiffness, p.gt_ratio * nc.damping,
                                 p.friction * std::max(nc.force, T(0)), c.dt);
  }
};

}  // namespace lbdem::dem
