#pragma once
// A rolling model defined outside lbdem, in one file: a constant rolling-resistance torque
// opposing the relative rolling spin (model A of Ai et al. 2011, Powder Technol. 206:269),
//   M_r = −μ_r R* max(F_n, 0) ω_t / |ω_t|,  ω_t the part of ω_i − ω_j normal to n,
// with no history. A sphere rolling without slip on a plane then decelerates at (5/7) μ_r g.
#include <algorithm>
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace extension {

namespace dem = lbdem::dem;
using lbdem::Real;

struct ConstantRollingTorque {
  static constexpr const char* name = "constant_torque";

  template <Real T>
  struct params {
    T friction = T(0);  ///< μ_r (dimensionless)
  };
  template <Real T>
  struct pair {
    T mu = 0;
  };
  template <Real T>
  static void check(const params<T>& p, int id) {
    lbdem::require(p.friction >= 0, "material ", id, ": rolling friction = ", p.friction,
                   " must be >= 0");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {std::sqrt(a.friction * b.friction)};
  }
  template <Real T, int D>
  static dem::Ang<T, D> torque(const pair<T>& p, const dem::NormalContact<T>& nc,
                               const dem::ContactKinematics<T, D>& c, dem::NoHistory&) {
    dem::Ang<T, D> w = c.w_rel;
    if constexpr (D == 3) w -= w.dot(c.n) * c.n;  // leave the twist to the twisting slot
    const T norm = w.norm();
    if (norm == T(0)) return dem::Ang<T, D>::Zero();
    return (-p.mu * c.r_eff * std::max(nc.force, T(0)) / norm) * w;
  }
};

}  // namespace extension
