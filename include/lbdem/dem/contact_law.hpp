#pragma once
// Contact laws as four compile-time slots, after LAMMPS `pair granular` (normal, damping,
// tangential, rolling; understood, not copied). A law sees one contact: the overlap δ, the unit
// normal n (from body j to body i), the effective radius and mass, the relative velocity of i's
// contact point and the relative spin, and its history; it returns the normal force magnitude on
// i (along +n), the tangential force on i and the rolling torque on i.
//
// The paper's law (Hooke + restitution damping + Coulomb-capped tangential spring):
//   using paper_law = ContactLaw<Hooke, RestitutionDamping, LinearHistory, NoRolling>;
// with Material::friction = 0.28.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <type_traits>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/material.hpp"
#include "lbdem/dem/vector_ops.hpp"

namespace lbdem::dem {

template <Real T, int D>
struct ContactKinematics {
  Vec<T, D> n;      ///< unit normal from j to i
  T delta;          ///< overlap (> 0 in contact)
  T r_eff;          ///< R_i R_j / (R_i + R_j); R_i for a wall
  T m_eff;          ///< m_i m_j / (m_i + m_j); m_i for a wall
  Vec<T, D> v_rel;  ///< velocity of i's contact point minus j's
  Ang<T, D> w_rel;  ///< ω_i − ω_j (rolling)
  T dt;
};

template <Real T, int D>
struct ContactResult {
  T fn;              ///< normal force on i along +n (elastic + damping)
  Vec<T, D> ft;      ///< tangential force on i
  Ang<T, D> t_roll;  ///< rolling-resistance torque on i (−t_roll on j)
};

// ---------------------------------------------------------------- normal slot
/// Linear spring F = k_n δ (Cundall & Strack 1979).
struct Hooke {
  static constexpr const char* name = "hooke";
  static constexpr bool is_hertz = false;
  template <Real T>
  static T force(const PairParams<T>& p, T delta, T) {
    return p.kn * delta;
  }
  template <Real T>
  static T stiffness(const PairParams<T>& p, T, T) {
    return p.kn;
  }
  template <Real T>
  static T energy(const PairParams<T>& p, T delta, T) {
    return T(0.5) * p.kn * delta * delta;
  }
  template <Real T>
  static void check(const Material<T>& m, int id) {
    require(m.stiffness > 0, "material ", id, ": stiffness = ", m.stiffness,
            " must be > 0 for the Hooke normal law");
  }
};

/// Hertz F = (4/3) E* √R* δ^{3/2}; contact stiffness dF/dδ = 2 E* √(R* δ).
struct Hertz {
  static constexpr const char* name = "hertz";
  static constexpr bool is_hertz = true;
  template <Real T>
  static T force(const PairParams<T>& p, T delta, T r_eff) {
    return T(4) / T(3) * p.e_star * std::sqrt(r_eff * delta) * delta;
  }
  template <Real T>
  static T stiffness(const PairParams<T>& p, T delta, T r_eff) {
    return 2 * p.e_star * std::sqrt(r_eff * delta);
  }
  template <Real T>
  static T energy(const PairParams<T>& p, T delta, T r_eff) {
    return T(8) / T(15) * p.e_star * std::sqrt(r_eff * delta) * delta * delta;
  }
  template <Real T>
  static void check(const Material<T>& m, int id) {
    require(m.youngs_modulus > 0, "material ", id, ": youngs_modulus = ", m.youngs_modulus,
            " must be > 0 (or +inf for a rigid body) for the Hertz normal law");
  }
};

// ---------------------------------------------------------------- damping slot
/// No dissipation (elastic).
struct NoDamping {
  static constexpr bool tsuji = false;
  static constexpr bool no_attraction = false;
  template <Real T>
  static T coefficient(const PairParams<T>&, T, T) {
    return T(0);
  }
};
/// Viscoelastic dashpot γ = 2 ζ √(k m*), ζ from the restitution e. With Hooke this gives e and
/// t_c exactly; with Hertz (k = dF/dδ) only approximately (use TsujiDamping there).
struct RestitutionDamping {
  static constexpr bool tsuji = false;
  static constexpr bool no_attraction = false;
  template <Real T>
  static T coefficient(const PairParams<T>& p, T k_contact, T m_eff) {
    return 2 * p.zeta * std::sqrt(k_contact * m_eff);
  }
};
/// Tsuji et al. 1992 dashpot γ = α √(m* K) δ^{1/4} = α √(2/3 · m* k(δ)) for Hertz, with α solved
/// from e (material.hpp), so the rebound velocity ratio is e at every impact speed.
struct TsujiDamping {
  static constexpr bool tsuji = true;
  static constexpr bool no_attraction = false;
  template <Real T>
  static T coefficient(const PairParams<T>& p, T k_contact, T m_eff) {
    return p.tsuji_alpha * std::sqrt(T(2) / T(3) * k_contact * m_eff);
  }
};

/// Wraps a damping slot so that the total normal force never pulls (F_n ≥ 0, as LAMMPS
/// `limit_damping`): the bodies part when the force vanishes. The Tsuji constant is then solved
/// for the clamped contact, so e is still exact; with Hooke the clamp makes e slightly larger
/// than the linear value (Schwager & Pöschel 2007).
template <class Dm>
struct NoAttraction : Dm {
  static constexpr bool no_attraction = true;
};

/// The damping constants a law needs from the material table.
template <class Dm>
constexpr Calibration calibration_of() {
  if constexpr (!Dm::tsuji)
    return Calibration::linear;
  else if constexpr (Dm::no_attraction)
    return Calibration::tsuji_no_attraction;
  else
    return Calibration::tsuji;
}

// ---------------------------------------------------------------- tangential slot
namespace detail {
/// Rotates a history vector into the plane normal to n, keeping its length (as the contact
/// frame turns, the stored spring turns with it instead of shrinking).
template <Real T, int D>
inline void rotate_into_plane(Vec<T, D>& h, const Vec<T, D>& n) {
  const T hn = h.dot(n);
  if (hn == T(0)) return;
  const T before = h.squaredNorm();
  h -= hn * n;
  const T after = h.squaredNorm();
  if (after > T(0)) h *= std::sqrt(before / after);
}

/// Spring-dashpot-slider on a history h driven by the velocity u: f = −k h − γ u, |f| ≤ f_max;
/// on slip the spring is reset so that it holds exactly the capped force.
template <Real T, int D>
inline Vec<T, D> spring_slider(Vec<T, D>& h, const Vec<T, D>& u, T k, T gamma, T f_max, T dt) {
  h += u * dt;
  Vec<T, D> f = -k * h - gamma * u;
  const T f2 = f.squaredNorm();
  if (f2 > f_max * f_max) {
    f *= f_max / std::sqrt(f2);
    if (k > T(0)) h = -(f + gamma * u) / k;
  }
  return f;
}
}  // namespace detail

/// No tangential force (frictionless).
struct NoTangential {
  static constexpr bool has_history = false;
  template <Real T>
  static T stiffness(const PairParams<T>&, T, T, T) {
    return T(0);
  }
};
/// Linear tangential spring k_t = (k_t/k_n) k_n with history and a Coulomb cap μ |F_n|
/// (Cundall & Strack 1979; LAMMPS `tangential linear_history`).
struct LinearHistory {
  static constexpr bool has_history = true;
  template <Real T>
  static T stiffness(const PairParams<T>& p, T k_normal, T, T) {
    return p.kt_ratio * k_normal;
  }
};
/// Mindlin no-slip tangential stiffness k_t = 8 G* √(R* δ), history and Coulomb cap
/// (LAMMPS `tangential mindlin`).
struct Mindlin {
  static constexpr bool has_history = true;
  template <Real T>
  static T stiffness(const PairParams<T>& p, T, T delta, T r_eff) {
    return 8 * p.g_star * std::sqrt(r_eff * delta);
  }
};

// ---------------------------------------------------------------- rolling slot
struct NoRolling {
  static constexpr bool has_history = false;
};
/// Spring-dashpot-slider rolling resistance (LAMMPS `rolling sds`): the rolling displacement
/// ξ += R* (ω_i − ω_j) × n dt, f_r = −k_r ξ − γ_r ξ̇, |f_r| ≤ μ_r |F_n|, torque R* n × f_r on i.
struct SDSRolling {
  static constexpr bool has_history = true;
};

// ---------------------------------------------------------------- concepts
template <class N>
concept NormalSlot = requires(const PairParams<double>& p, const Material<double>& m) {
  { N::force(p, 1.0, 1.0) } -> std::convertible_to<double>;
  { N::stiffness(p, 1.0, 1.0) } -> std::convertible_to<double>;
  { N::energy(p, 1.0, 1.0) } -> std::convertible_to<double>;
  N::check(m, 0);
  { N::is_hertz } -> std::convertible_to<bool>;
};
template <class Dm>
concept DampingSlot = requires(const PairParams<double>& p) {
  { Dm::coefficient(p, 1.0, 1.0) } -> std::convertible_to<double>;
  { Dm::tsuji } -> std::convertible_to<bool>;
  { Dm::no_attraction } -> std::convertible_to<bool>;
};
template <class Tg>
concept TangentialSlot = requires(const PairParams<double>& p) {
  { Tg::stiffness(p, 1.0, 1.0, 1.0) } -> std::convertible_to<double>;
  { Tg::has_history } -> std::convertible_to<bool>;
};
template <class R>
concept RollingSlot = std::same_as<R, NoRolling> || std::same_as<R, SDSRolling>;

/// A contact law composed of the four slots.
template <class Normal, class Damping, class Tangential, class Rolling>
struct ContactLaw {
  static_assert(NormalSlot<Normal>,
                "lbdem::dem::ContactLaw: the first (normal) slot must be a normal model with "
                "force(), stiffness(), energy(), check() and is_hertz, e.g. Hooke or Hertz");
  static_assert(DampingSlot<Damping>,
                "lbdem::dem::ContactLaw: the second (damping) slot must provide "
                "coefficient(pair, k, m_eff), e.g. RestitutionDamping, TsujiDamping or NoDamping");
  static_assert(TangentialSlot<Tangential>,
                "lbdem::dem::ContactLaw: the third (tangential) slot must provide stiffness() and "
                "has_history, e.g. LinearHistory, Mindlin or NoTangential");
  static_assert(
      RollingSlot<Rolling>,
      "lbdem::dem::ContactLaw: the fourth (rolling) slot must be NoRolling or SDSRolling");
  static_assert(!Damping::tsuji || Normal::is_hertz,
                "lbdem::dem::ContactLaw: TsujiDamping is calibrated for the Hertz δ^{3/2} law; "
                "with Hooke use RestitutionDamping, which is exact for a linear spring");

  using normal = Normal;
  using damping = Damping;
  using tangential = Tangential;
  using rolling = Rolling;
  static constexpr bool tangential_history = Tangential::has_history;
  static constexpr bool rolling_history = Rolling::has_history;

  template <Real T>
  static void check(const Material<T>& m, int id) {
    Normal::check(m, id);
  }

  /// Forces of one contact; ht, hr are its tangential and rolling histories (unused if the slot
  /// keeps none).
  template <Real T, int D>
  static ContactResult<T, D> evaluate(const PairParams<T>& p, const ContactKinematics<T, D>& c,
                                      Vec<T, D>& ht, Vec<T, D>& hr) {
    ContactResult<T, D> r;
    const T kn = Normal::stiffness(p, c.delta, c.r_eff);
    const T gn = Damping::coefficient(p, kn, c.m_eff);
    const T vn = c.v_rel.dot(c.n);
    r.fn = Normal::force(p, c.delta, c.r_eff) - gn * vn;
    if constexpr (Damping::no_attraction) r.fn = std::max(r.fn, T(0));
    // Coulomb and rolling caps act on the compressive part only: a tensile (damping) normal
    // force carries no friction.
    const T fn_abs = std::max(r.fn, T(0));
    if constexpr (Tangential::has_history) {
      const Vec<T, D> vt = c.v_rel - vn * c.n;
      detail::rotate_into_plane(ht, c.n);
      const T kt = Tangential::stiffness(p, kn, c.delta, c.r_eff);
      r.ft = detail::spring_slider(ht, vt, kt, p.gt_ratio * gn, p.friction * fn_abs, c.dt);
    } else {
      r.ft.setZero();
    }
    if constexpr (Rolling::has_history) {
      const Vec<T, D> u = c.r_eff * cross<T, D>(c.w_rel, c.n);
      detail::rotate_into_plane(hr, c.n);
      const Vec<T, D> fr =
          detail::spring_slider(hr, u, p.kr_ratio * kn, p.gr_ratio * gn, p.mu_roll * fn_abs, c.dt);
      r.t_roll = c.r_eff * cross<T, D>(c.n, fr);
    } else {
      r.t_roll.setZero();
    }
    return r;
  }
};

/// The paper's law (Ge et al. 2024, MechSys): Hooke + restitution damping + Coulomb tangential.
using paper_law = ContactLaw<Hooke, RestitutionDamping, LinearHistory, NoRolling>;
/// Hertz–Mindlin with Tsuji damping and no attraction (Chung & Ooi 2011 benchmarks).
using hertz_mindlin = ContactLaw<Hertz, NoAttraction<TsujiDamping>, Mindlin, NoRolling>;

}  // namespace lbdem::dem
