#pragma once
// Orthogonal moment bases for MRT, written as polynomials of the velocity components so that
// they do not depend on the ordering of the lattice's velocities.
//  - D2Q9: Lallemand & Luo 2000, Phys. Rev. E 61:6546, eq. (9): rho, e, eps, jx, qx, jy, qy,
//    pxx, pxy.
//  - D3Q19: d'Humieres, Ginzburg, Krafczyk, Lallemand & Luo 2002, Phil. Trans. R. Soc. A 360:437,
//    eq. (2.9)-(2.11): rho, e, eps, j, q, 3pxx, 3pixx, pww, piww, pxy, pyz, pxz, m.
// Each row has a group: conserved (not relaxed), shear (relaxed with 1/tau: sets the viscosity),
// or an index into the operator's free rates.
#include <array>

#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/lattice/d3q19.hpp"

namespace lbdem::lbm {

namespace mrt {
inline constexpr int conserved = -1;
inline constexpr int shear = -2;
}  // namespace mrt

/// Primary template: no basis. MRT<L> checks for this and explains which lattices have one.
template <class L>
struct MrtBasis {
  static constexpr bool defined = false;
};

namespace detail {
template <class L, class Poly>
consteval std::array<std::array<int, L::Q>, L::Q> moment_matrix(Poly poly) {
  std::array<std::array<int, L::Q>, L::Q> m{};
  for (int k = 0; k < L::Q; ++k)
    for (int i = 0; i < L::Q; ++i) {
      const int cx = L::c[i][0];
      const int cy = L::c[i][1];
      const int cz = L::D == 3 ? L::c[i][L::D - 1] : 0;
      m[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = poly(k, cx, cy, cz);
    }
  return m;
}
template <std::size_t Q>
consteval std::array<int, Q> row_norms(const std::array<std::array<int, Q>, Q>& m) {
  std::array<int, Q> n{};
  for (std::size_t k = 0; k < Q; ++k)
    for (std::size_t i = 0; i < Q; ++i) n[k] += m[k][i] * m[k][i];
  return n;
}
/// Lallemand & Luo 2000 eq. (9), row k at velocity (cx, cy).
constexpr int d2q9_moment(int k, int cx, int cy, int /*cz*/) {
  const int c2 = cx * cx + cy * cy;
  switch (k) {
    case 0:
      return 1;
    case 1:
      return -4 + 3 * c2;
    case 2:
      return (8 - 21 * c2 + 9 * c2 * c2) / 2;
    case 3:
      return cx;
    case 4:
      return (-5 + 3 * c2) * cx;
    case 5:
      return cy;
    case 6:
      return (-5 + 3 * c2) * cy;
    case 7:
      return cx * cx - cy * cy;
    default:
      return cx * cy;
  }
}
/// d'Humieres et al. 2002 eq. (2.9)-(2.11), row k at velocity (cx, cy, cz).
constexpr int d3q19_moment(int k, int cx, int cy, int cz) {
  const int c2 = cx * cx + cy * cy + cz * cz;
  switch (k) {
    case 0:
      return 1;
    case 1:
      return 19 * c2 - 30;
    case 2:
      return (21 * c2 * c2 - 53 * c2 + 24) / 2;
    case 3:
      return cx;
    case 4:
      return (5 * c2 - 9) * cx;
    case 5:
      return cy;
    case 6:
      return (5 * c2 - 9) * cy;
    case 7:
      return cz;
    case 8:
      return (5 * c2 - 9) * cz;
    case 9:
      return 3 * cx * cx - c2;
    case 10:
      return (3 * c2 - 5) * (3 * cx * cx - c2);
    case 11:
      return cy * cy - cz * cz;
    case 12:
      return (3 * c2 - 5) * (cy * cy - cz * cz);
    case 13:
      return cx * cy;
    case 14:
      return cy * cz;
    case 15:
      return cx * cz;
    case 16:
      return (cy * cy - cz * cz) * cx;
    case 17:
      return (cz * cz - cx * cx) * cy;
    default:
      return (cx * cx - cy * cy) * cz;
  }
}
}  // namespace detail

template <>
struct MrtBasis<lattice::D2Q9> {
  static constexpr bool defined = true;
  /// Free rates; defaults are Lallemand & Luo's (2000, section IV) choice.
  struct Rates {
    double e = 1.64;    ///< energy (sets the bulk viscosity)
    double eps = 1.54;  ///< energy square
    double q = 1.9;     ///< energy flux
  };
  static constexpr int rate_count = 3;
  static constexpr std::array<double, rate_count> to_array(const Rates& r) {
    return {r.e, r.eps, r.q};
  }

  static constexpr std::array<int, 9> group = {mrt::conserved, 0, 1,          mrt::conserved, 2,
                                               mrt::conserved, 2, mrt::shear, mrt::shear};
  static constexpr auto M = detail::moment_matrix<lattice::D2Q9>(detail::d2q9_moment);
  static constexpr auto norm = detail::row_norms(M);
};

template <>
struct MrtBasis<lattice::D3Q19> {
  static constexpr bool defined = true;
  /// Free rates; defaults are d'Humieres et al.'s (2002, section 2c) choice.
  struct Rates {
    double e = 1.19;   ///< s1, energy (bulk viscosity)
    double eps = 1.4;  ///< s2, energy square
    double q = 1.2;    ///< s4 = s6 = s8, energy flux
    double pi = 1.4;   ///< s10 = s12, fourth-order pi moments
    double m = 1.98;   ///< s16..s18, third-order m moments
  };
  static constexpr int rate_count = 5;
  static constexpr std::array<double, rate_count> to_array(const Rates& r) {
    return {r.e, r.eps, r.q, r.pi, r.m};
  }

  static constexpr std::array<int, 19> group = {mrt::conserved,
                                                0,
                                                1,
                                                mrt::conserved,
                                                2,
                                                mrt::conserved,
                                                2,
                                                mrt::conserved,
                                                2,
                                                mrt::shear,
                                                3,
                                                mrt::shear,
                                                3,
                                                mrt::shear,
                                                mrt::shear,
                                                mrt::shear,
                                                4,
                                                4,
                                                4};
  static constexpr auto M = detail::moment_matrix<lattice::D3Q19>(detail::d3q19_moment);
  static constexpr auto norm = detail::row_norms(M);
};

}  // namespace lbdem::lbm
