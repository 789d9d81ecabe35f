#pragma once
// Damping slot: the Tsuji et al. 1992 dashpot η_n = α √(m* K) δ^{1/4} = α √(2/3 · m* k(δ)) of a
// Hertzian δ^{3/2} law (K = F/δ^{3/2}, k = dF/dδ; LAMMPS `tsuji`), with α solved from the
// restitution e by integrating the dimensionless contact s'' = −s^{3/2} − α s^{1/4} s' (RK4), so
// the rebound velocity ratio is e at every impact speed; under NoAttraction<TsujiDamping> α is
// solved for the clamped contact (F ≥ 0), so e stays exact.
//   parameters  restitution e ∈ (0, 1]
//   mixing      e: geometric mean; α solved per pair (a few ms each)
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

/// Whether the total normal force of a contact may pull the bodies together (a dashpot at the end
/// of a contact does) or is clamped at zero, the bodies parting when it vanishes.
enum class Attraction { allowed, clamped };

/// Restitution of the dimensionless Hertz–Tsuji contact s'' = −s^{3/2} − α s^{1/4} s', s(0) = 0,
/// s'(0) = 1 (RK4). Returns 0 if the body never leaves the contact.
inline double tsuji_restitution(double alpha, Attraction attraction = Attraction::allowed) {
  const bool clamp = attraction == Attraction::clamped;
  auto acc = [alpha, clamp](double s, double u) {
    const double sp = s > 0 ? s : 0.0;
    const double a = -sp * std::sqrt(sp) - alpha * std::sqrt(std::sqrt(sp)) * u;
    return clamp && a > 0 ? 0.0 : a;
  };
  double s = 0, u = 1;
  const double h = 5e-4;
  for (int it = 0; it < 400000; ++it) {
    const double k1s = u, k1u = acc(s, u);
    const double k2s = u + 0.5 * h * k1u, k2u = acc(s + 0.5 * h * k1s, u + 0.5 * h * k1u);
    const double k3s = u + 0.5 * h * k2u, k3u = acc(s + 0.5 * h * k2s, u + 0.5 * h * k2u);
    const double k4s = u + h * k3u, k4u = acc(s + h * k3s, u + h * k3u);
    const double sn = s + h / 6 * (k1s + 2 * k2s + 2 * k3s + k4s);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (it > 0 && sn <= 0) {
      const double frac = s / (s - sn);  // linear interpolation of the exit velocity
      return -(u + frac * (un - u));
    }
    s = sn, u = un;
  }
  return 0.0;
}

/// Tsuji α giving restitution e (bisection on the monotone e(α)).
inline double tsuji_alpha_from_restitution(double e, Attraction attraction = Attraction::allowed) {
  if (e >= 1.0) return 0.0;
  double lo = 0, hi = 1;
  while (tsuji_restitution(hi, attraction) > e) hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_restitution(mid, attraction) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct TsujiDamping {
  static constexpr const char* name = "tsuji";

  template <Real T>
  struct params {
    T restitution = T(0.5);  ///< e ∈ (0, 1]
  };
  template <Real T>
  struct pair {
    T restitution = 1;
    T alpha = 0;  ///< Tsuji's α for this e
  };
  template <Real T>
  static params<T> from(const Material<T>& m) {
    return {m.restitution};
  }
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.restitution > 0 && p.restitution <= 1, "material ", id,
            ": restitution = ", p.restitution, " must be in (0, 1]");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b,
                     Attraction attraction = Attraction::allowed) {
    pair<T> p;
    p.restitution = std::sqrt(a.restitution * b.restitution);
    p.alpha = T(tsuji_alpha_from_restitution(double(p.restitution), attraction));
    return p;
  }
  template <class Normal>
  static consteval bool fits() {
    static_assert(Normal::exponent == 1.5,
                  "lbdem::dem::TsujiDamping is calibrated for a Hertzian delta^{3/2} normal law "
                  "(Hertz, HertzKn); with Hooke use RestitutionDamping, which is exact for a "
                  "linear spring");
    return true;
  }

  template <Real T, int D>
  static T coefficient(const pair<T>& p, const NormalForce<T>& f,
                       const ContactKinematics<T, D>& c) {
    return p.alpha * std::sqrt(T(2) / T(3) * f.stiffness * c.m_eff);
  }
};

}  // namespace lbdem::dem
