#pragma once
// Tangential slot: the Mindlin no-slip stiffness k_t = 8 G* √(R* δ) with history, a dashpot
// η_t = (γ_t/γ_n) η_n and the Coulomb slider |F_t| ≤ μ max(F_n, 0) (Mindlin 1949; LAMMPS
// `tangential mindlin`); history as LinearHistory.
//   parameters  youngs_modulus E, poisson_ratio ν (for G*), friction μ, damping_ratio γ_t/γ_n
//   mixing      1/G* = 2 (2 − ν1)(1 + ν1)/E1 + 2 (2 − ν2)(1 + ν2)/E2; μ, γ_t/γ_n geometric mean
#include <algorithm>
#include <cmath>
#include <limits>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

struct Mindlin {
  static constexpr const char* name = "mindlin";

  template <Real T>
  struct params {
    T youngs_modulus = T(0);  ///< E (Pa); +inf for a rigid body
    T poisson_ratio = T(0.3);
    T friction = T(0.5);     ///< Coulomb μ
    T damping_ratio = T(0);  ///< γ_t / γ_n
  };
  template <Real T>
  struct pair {
    T g_star = 0;  ///< effective shear modulus G*
    T friction = 0, gt_ratio = 0;
  };
  template <Real T, int D>
  using history = Vec<T, D>;

  template <Real T>
  static params<T> from(const Material<T>& m) {
    return {m.youngs_modulus, m.poisson_ratio, m.friction, m.tangential_damping_ratio};
  }
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.youngs_modulus > 0, "material ", id, ": youngs_modulus = ", p.youngs_modulus,
            " must be > 0 (or +inf for a rigid body) for the Mindlin tangential law");
    require(p.poisson_ratio > -1 && p.poisson_ratio <= T(0.5), "material ", id,
            ": poisson_ratio = ", p.poisson_ratio, " must be in (-1, 0.5]");
    require(p.friction >= 0, "material ", id, ": friction = ", p.friction, " must be >= 0");
    require(p.damping_ratio >= 0, "material ", id, ": tangential_damping_ratio = ", p.damping_ratio,
            " must be >= 0");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    const auto shear_compliance = [](const params<T>& m) {
      return m.youngs_modulus > 0
                 ? 2 * (2 - m.poisson_ratio) * (1 + m.poisson_ratio) / m.youngs_modulus
                 : std::numeric_limits<T>::infinity();
    };
    return {T(1) / (shear_compliance(a) + shear_compliance(b)),
            detail::geometric_mean(a.friction, b.friction),
            detail::geometric_mean(a.damping_ratio, b.damping_ratio)};
  }

  template <Real T, int D>
  static Vec<T, D> force(const pair<T>& p, const NormalContact<T>& nc,
                         const ContactKinematics<T, D>& c, Vec<T, D>& h) {
    const Vec<T, D> vt = c.v_rel - nc.vn * c.n;
    detail::rotate_into_plane(h, c.n);
    const T kt = 8 * p.g_star * std::sqrt(c.r_eff * c.delta);
    return detail::spring_slider(h, vt, kt, p.gt_ratio * nc.damping,
                                 p.friction * std::max(nc.force, T(0)), c.dt);
  }
};

}  // namespace lbdem::dem
