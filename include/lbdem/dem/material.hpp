#pragma once
// Materials and the symmetric per-pair parameter table.
//
// Each material carries the parameters of every contact-law slot; the law compiled into a model
// reads only the ones it needs. Unlike pairs are mixed as follows (override any pair with
// MaterialTable::set_pair):
//   Hooke stiffness      k = 2 k1 k2 / (k1 + k2)  (two springs of 2k in series; k_ii = k_i)
//   Hertz moduli         1/E* = (1-ν1²)/E1 + (1-ν2²)/E2,  1/G* = 2(2-ν1)(1+ν1)/E1 +
//   2(2-ν2)(1+ν2)/E2
//                        (an infinite E is a rigid body: its term vanishes)
//   restitution, friction, rolling friction, stiffness/damping ratios: geometric mean
//                        (as LAMMPS pair granular mixes its non-elastic coefficients)
// From the pair restitution e the table precomputes the damping constants:
//   Hooke (linear dashpot): ζ = −ln e / √(π² + ln² e), exact for the linear spring-dashpot;
//   Hertz + Tsuji dashpot F = −α √(m* K) δ^¼ δ̇: α solved from e by integrating the
//   dimensionless contact ODE s'' = −s^{3/2} − α s^{1/4} s' (velocity independent, so exact),
//   with or without the no-attraction clamp F ≥ 0.
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::dem {

template <Real T>
struct Material {
  T density = T(2500);       ///< kg/m³ (2D: mass per unit thickness = ρ π r²)
  T stiffness = T(0);        ///< Hooke normal stiffness k_n (N/m; 2D: N/m per m)
  T youngs_modulus = T(0);   ///< Hertz / Mindlin E (Pa); +inf for a rigid body
  T poisson_ratio = T(0.3);  ///< ν in (−1, 0.5]
  T restitution = T(0.5);    ///< normal coefficient of restitution e in (0, 1]
  T damping_ratio = T(-1);   ///< if ≥ 0, Hooke ζ used instead of e (must be < 1)
  T friction = T(0.5);       ///< Coulomb sliding friction μ ≥ 0
  T tangential_stiffness_ratio = T(2) / T(7);  ///< k_t / k_n for the linear tangential spring
  T tangential_damping_ratio = T(0);           ///< γ_t / γ_n
  T rolling_friction = T(0);                   ///< SDS rolling slider μ_r (dimensionless) ≥ 0
  T rolling_stiffness_ratio = T(0);            ///< SDS k_r / k_n (k_n the normal contact stiffness)
  T rolling_damping_ratio = T(0);              ///< SDS γ_r / γ_n
};

/// Mixed parameters of one material pair, with the damping constants the laws need.
template <Real T>
struct PairParams {
  T kn = 0;      ///< Hooke normal stiffness
  T e_star = 0;  ///< Hertz effective modulus E*
  T g_star = 0;  ///< Mindlin effective shear modulus G*
  T restitution = 1;
  T zeta = 0;         ///< linear-dashpot damping ratio (from e unless given)
  T tsuji_alpha = 0;  ///< Tsuji dashpot constant (from e)
  T friction = 0;
  T kt_ratio = T(2) / T(7);
  T gt_ratio = 0;
  T mu_roll = 0;
  T kr_ratio = 0;
  T gr_ratio = 0;
};

/// Damping ratio ζ of a linear spring-dashpot with restitution e (exact).
template <Real T>
T damping_ratio_from_restitution(T e) {
  const T l = std::log(e);
  return -l / std::sqrt(std::numbers::pi_v<T> * std::numbers::pi_v<T> + l * l);
}

/// Restitution of the dimensionless Hertz–Tsuji contact s'' = −s^{3/2} − α s^{1/4} s', s(0)=0,
/// s'(0)=1 (RK4). With no_attraction the force is clamped at zero (the bodies part when it
/// vanishes). Returns 0 if the body never leaves the contact.
inline double tsuji_restitution(double alpha, bool no_attraction = false) {
  auto acc = [alpha, no_attraction](double s, double u) {
    const double sp = s > 0 ? s : 0.0;
    const double a = -sp * std::sqrt(sp) - alpha * std::sqrt(std::sqrt(sp)) * u;
    return no_attraction && a > 0 ? 0.0 : a;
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
inline double tsuji_alpha_from_restitution(double e, bool no_attraction = false) {
  if (e >= 1.0) return 0.0;
  double lo = 0, hi = 1;
  while (tsuji_restitution(hi, no_attraction) > e) hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_restitution(mid, no_attraction) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Which damping constants a table solves for (the Tsuji one costs a few ms per pair).
enum class Calibration { linear, tsuji, tsuji_no_attraction };

template <Real T>
void validate_material(const Material<T>& m, int id) {
  require(m.density > 0 && std::isfinite(m.density), "material ", id, ": density = ", m.density,
          " must be finite and > 0");
  require(m.stiffness >= 0, "material ", id, ": stiffness = ", m.stiffness, " must be >= 0");
  require(m.youngs_modulus >= 0, "material ", id, ": youngs_modulus = ", m.youngs_modulus,
          " must be >= 0");
  require(m.poisson_ratio > -1 && m.poisson_ratio <= T(0.5), "material ", id,
          ": poisson_ratio = ", m.poisson_ratio, " must be in (-1, 0.5]");
  require(m.restitution > 0 && m.restitution <= 1, "material ", id,
          ": restitution = ", m.restitution, " must be in (0, 1]");
  require(
      m.damping_ratio < 1, "material ", id, ": damping_ratio = ", m.damping_ratio,
      " makes the contact overdamped; allowed range [0, 1) (negative: derive from restitution)");
  require(m.friction >= 0, "material ", id, ": friction = ", m.friction, " must be >= 0");
  require(m.tangential_stiffness_ratio >= 0, "material ", id,
          ": tangential_stiffness_ratio = ", m.tangential_stiffness_ratio, " must be >= 0");
  require(m.tangential_damping_ratio >= 0, "material ", id,
          ": tangential_damping_ratio = ", m.tangential_damping_ratio, " must be >= 0");
  require(m.rolling_friction >= 0 && m.rolling_stiffness_ratio >= 0 && m.rolling_damping_ratio >= 0,
          "material ", id, ": rolling parameters must be >= 0 (got mu_r = ", m.rolling_friction,
          ", k_r/k_n = ", m.rolling_stiffness_ratio, ", g_r/g_n = ", m.rolling_damping_ratio, ")");
}

/// Symmetric table of pair parameters over a list of materials.
template <Real T>
class MaterialTable {
 public:
  /// cal: which damping constants to solve for (the System picks it from its law).
  explicit MaterialTable(Calibration cal = Calibration::tsuji) : cal_(cal) {}

  /// Adds a material and returns its id.
  int add(const Material<T>& m) {
    validate_material(m, static_cast<int>(mats_.size()));
    mats_.push_back(m);
    const int n = static_cast<int>(mats_.size());
    std::vector<PairParams<T>> grown(static_cast<std::size_t>(n * n));
    for (int a = 0; a < n - 1; ++a)
      for (int b = 0; b < n - 1; ++b) grown[idx(a, b, n)] = pairs_[idx(a, b, n - 1)];
    for (int a = 0; a < n; ++a) {
      grown[idx(a, n - 1, n)] = grown[idx(n - 1, a, n)] = mix(mats_[std::size_t(a)], m, cal_);
    }
    pairs_ = std::move(grown);
    return n - 1;
  }

  /// Replaces the mixed parameters of pair (a, b) with those of one material `m` (e.g. measured
  /// particle–wall values), symmetric.
  void set_pair(int a, int b, const Material<T>& m) {
    check_id(a), check_id(b);
    validate_material(m, a);
    pairs_[idx(a, b, size())] = pairs_[idx(b, a, size())] = mix(m, m, cal_);
  }

  [[nodiscard]] const PairParams<T>& pair(int a, int b) const { return pairs_[idx(a, b, size())]; }
  [[nodiscard]] const Material<T>& material(int a) const { return mats_[std::size_t(a)]; }
  [[nodiscard]] int size() const { return static_cast<int>(mats_.size()); }
  void check_id(int a) const {
    require(a >= 0 && a < size(), "material id = ", a, " is not defined; allowed range [0, ",
            size() - 1, "]");
  }

  /// Mixing rules (see the file comment).
  static PairParams<T> mix(const Material<T>& a, const Material<T>& b,
                           Calibration cal = Calibration::tsuji) {
    PairParams<T> p;
    const auto gm = [](T x, T y) { return std::sqrt(x * y); };
    if (a.stiffness > 0 && b.stiffness > 0) {
      if (std::isinf(a.stiffness))
        p.kn = 2 * b.stiffness;
      else if (std::isinf(b.stiffness))
        p.kn = 2 * a.stiffness;
      else
        p.kn = 2 * a.stiffness * b.stiffness / (a.stiffness + b.stiffness);
    }
    const auto compliance = [](const Material<T>& m) {
      return m.youngs_modulus > 0 ? (1 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus
                                  : std::numeric_limits<T>::infinity();
    };
    const auto shear_compliance = [](const Material<T>& m) {
      return m.youngs_modulus > 0
                 ? 2 * (2 - m.poisson_ratio) * (1 + m.poisson_ratio) / m.youngs_modulus
                 : std::numeric_limits<T>::infinity();
    };
    p.e_star = T(1) / (compliance(a) + compliance(b));
    p.g_star = T(1) / (shear_compliance(a) + shear_compliance(b));
    p.restitution = gm(a.restitution, b.restitution);
    if (a.damping_ratio >= 0 && b.damping_ratio >= 0) {
      p.zeta = gm(a.damping_ratio, b.damping_ratio);
    } else {
      p.zeta = damping_ratio_from_restitution(p.restitution);
    }
    if (cal != Calibration::linear)
      p.tsuji_alpha = T(tsuji_alpha_from_restitution(double(p.restitution),
                                                     cal == Calibration::tsuji_no_attraction));
    p.friction = gm(a.friction, b.friction);
    p.kt_ratio = gm(a.tangential_stiffness_ratio, b.tangential_stiffness_ratio);
    p.gt_ratio = gm(a.tangential_damping_ratio, b.tangential_damping_ratio);
    p.mu_roll = gm(a.rolling_friction, b.rolling_friction);
    p.kr_ratio = gm(a.rolling_stiffness_ratio, b.rolling_stiffness_ratio);
    p.gr_ratio = gm(a.rolling_damping_ratio, b.rolling_damping_ratio);
    return p;
  }

 private:
  static std::size_t idx(int a, int b, int n) { return std::size_t(a * n + b); }
  std::vector<Material<T>> mats_;
  std::vector<PairParams<T>> pairs_;
  Calibration cal_ = Calibration::tsuji;
};

}  // namespace lbdem::dem
