#pragma once
// Tangential slots of LAMMPS `pair gran/hooke/history` (ShearHistory) and `pair gran/hertz/history`
// (HertzShearHistory), with fix wall/gran for walls, as their source computes them:
//   v_t   slip velocity with the full radii as lever arms, v_rel − (v_rel·n) n
//   ξ     ξ += v_t Δt, then its normal part is removed, ξ −= (ξ·n) n (projected, not rotated:
//         its length is not kept)
//   F_t   = −s (k_t ξ + m* γ_t v_t),  s = 1 (Hooke) or a = √(R* δ) (Hertz)
//   cap   |F_t| ≤ μ |F_n| with F_n the total normal force, dashpot included (a tensile dashpot
//         force carries friction too); on slip ξ = (μ|F_n|/|F_t|)(ξ + m* γ_t v_t/k_t)
//         − m* γ_t v_t/k_t and F_t is scaled to the cap; if |ξ| was 0 after the increment F_t = 0
//   torque −R_i n × F_t on i and −R_j n × F_t on j
// lbdem's own LinearHistory keeps the history's length when it turns, caps at μ max(F_n, 0) and
// acts at the contact point (docs/guide-dem.md compares the two).
//   parameters  stiffness k_t > 0 (N/m; Pa for HertzShearHistory), damping γ_t ≥ 0 (1/s;
//               1/(s m)), friction μ (xmu) ∈ [0, 1e4]; dem::lammps::gran_material fills them
//               from pair_style's arguments (k_t NULL = 2/7 k_n, γ_t NULL = γ_n/2,
//               dampflag 0: γ_t = 0)
//   mixing      geometric mean of each (the gran/* styles have one global set)
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

namespace detail {
/// Whether the LAMMPS shear force is scaled by the contact radius a = √(R* δ) (gran/hertz).
enum class ShearScale { none, contact_radius };

template <ShearScale Scale>
struct GranShearHistory {
  static constexpr LeverArm lever_arm = LeverArm::radius;

  template <Real T>
  struct params {
    T stiffness = T(0);  ///< k_t
    T damping = T(0);    ///< γ_t
    T friction = T(0);   ///< μ (LAMMPS xmu)
  };
  template <Real T>
  struct pair {
    T kt = 0, gamma_t = 0, friction = 0;
  };
  template <Real T, int D>
  using history = Vec<T, D>;

  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.stiffness > 0 && std::isfinite(p.stiffness), "material ", id,
            ": tangential stiffness k_t = ", p.stiffness,
            " must be finite and > 0 (the slip reset divides by it)");
    require(p.damping >= 0 && std::isfinite(p.damping), "material ", id,
            ": tangential damping gamma_t = ", p.damping, " must be finite and >= 0");
    require(p.friction >= 0 && p.friction <= T(1e4), "material ", id,
            ": friction xmu = ", p.friction, " must be in [0, 1e4]");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {geometric_mean(a.stiffness, b.stiffness), geometric_mean(a.damping, b.damping),
            geometric_mean(a.friction, b.friction)};
  }

  template <Real T, int D>
  static Vec<T, D> force(const pair<T>& p, const NormalContact<T>& nc,
                         const ContactKinematics<T, D>& c, Vec<T, D>& shear) {
    const Vec<T, D> vt = c.v_rel - nc.vn * c.n;
    shear += vt * c.dt;
    const T shrmag = shear.norm();
    shear -= shear.dot(c.n) * c.n;
    const T eta_t = c.m_eff * p.gamma_t;
    T scale = T(1);
    if constexpr (Scale == ShearScale::contact_radius) scale = std::sqrt(c.r_eff * c.delta);
    Vec<T, D> fs = -scale * (p.kt * shear + eta_t * vt);
    const T fs_mag = fs.norm();
    const T fn = p.friction * std::abs(nc.force);
    if (fs_mag > fn) {
      if (shrmag != T(0)) {
        const Vec<T, D> damp = eta_t * vt / p.kt;
        shear = (fn / fs_mag) * (shear + damp) - damp;
        fs *= fn / fs_mag;
      } else {
        fs.setZero();
      }
    }
    return fs;
  }
};
}  // namespace detail

/// LAMMPS pair gran/hooke/history's tangential force: F_t = −(k_t ξ + m* γ_t v_t), |F_t| ≤ μ|F_n|.
struct ShearHistory : detail::GranShearHistory<detail::ShearScale::none> {
  static constexpr const char* name = "gran/hooke/history shear";
};
/// LAMMPS pair gran/hertz/history's: F_t = −√(R* δ) (k_t ξ + m* γ_t v_t), |F_t| ≤ μ|F_n|.
struct HertzShearHistory : detail::GranShearHistory<detail::ShearScale::contact_radius> {
  static constexpr const char* name = "gran/hertz/history shear";
};

}  // namespace lbdem::dem
