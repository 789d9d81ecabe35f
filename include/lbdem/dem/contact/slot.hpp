#pragma once
// The five slots of a contact law and what each must provide, after LAMMPS `pair granular`
// (whose sub-models are the model, understood, not copied): normal, damping, tangential, rolling
// and twisting, each an independent struct of static members in a file of its own, owning its
// parameters, its mixing rule, its force, its history and (normal slot) its contact time.
//
//   every slot   params<T>       its per-material parameters (what a user sets)
//                pair<T>         its parameters of one material pair, precomputed by mix
//                mix(a, b)       params × params → pair: the mixing rule
//                check(p, id)    throws InputError naming the value and the allowed range
//                from(m)         optional: its params read from the flat dem::Material
//                history<T, D>   optional: per-contact state (default: NoHistory); zeroed when a
//                                contact begins, carried across neighbour-list rebuilds
//   normal       force(pair, δ, R*) → NormalForce{F_el, dF_el/dδ};  energy(pair, δ, R*);
//                exponent (F_el ∝ δ^exponent);
//                step_limit<Damping>(pair, own params, damping pair, StepScale) → StepLimit
//   damping      coefficient(pair, NormalForce, kinematics) → η_n, the dashpot F_d = −η_n v_n;
//                optional damping_ratio(pair, k, m*) (the contact time of a linear spring),
//                optional clamps_attraction (the total normal force never pulls), optional
//                fits<Normal>() (a static_assert naming the normal laws it is calibrated for)
//   tangential   force(pair, NormalContact, kinematics, history&) → F_t on i;
//                optional lever_arm (LeverArm::contact_point unless it says LeverArm::radius)
//   rolling,     torque(pair, NormalContact, kinematics, history&) → a couple on i (−couple on j)
//   twisting
// WithoutParameters gives a slot with nothing to set its params, pair, mix, check and from.
// The laws' hot loop calls these as inline static functions: no virtual call, no allocation.
#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <type_traits>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/material.hpp"
#include "lbdem/dem/vector_ops.hpp"

namespace lbdem::dem {

/// One contact as the system hands it to a law.
template <Real T, int D>
struct ContactKinematics {
  Vec<T, D> n;      ///< unit normal from j to i
  T delta;          ///< overlap (> 0 in contact)
  T r_eff;          ///< R_i R_j / (R_i + R_j); R_i for a wall
  T m_eff;          ///< m_i m_j / (m_i + m_j); m_i for a wall or a fixed partner
  Vec<T, D> v_rel;  ///< velocity of i's contact point minus j's (lever arms: the tangential slot's)
  Ang<T, D> w_rel;  ///< ω_i − ω_j (rolling, twisting)
  T dt;
};

/// The normal slot's elastic force and contact stiffness at one overlap.
template <Real T>
struct NormalForce {
  T force;      ///< F_el ≥ 0, repulsive along +n
  T stiffness;  ///< dF_el/dδ
};

/// What the normal and damping slots leave for the tangential, rolling and twisting slots.
template <Real T>
struct NormalContact {
  T stiffness;  ///< dF_el/dδ of the normal slot
  T damping;    ///< η_n, the normal dashpot coefficient (F_d = −η_n v_n)
  T vn;         ///< normal relative velocity v_rel·n (> 0: the bodies separate)
  T force;      ///< total normal force on i along +n (elastic + dashpot, after any clamp)
};

/// The forces of one contact.
template <Real T, int D>
struct ContactResult {
  T fn;              ///< normal force on i along +n (elastic + damping)
  Vec<T, D> ft;      ///< tangential force on i
  Ang<T, D> couple;  ///< rolling and twisting torque on i (−couple on j)
};

/// The history of a slot that keeps none.
struct NoHistory {};

/// Where the tangential force acts, for the slip velocity and the torque.
enum class LeverArm {
  contact_point,  ///< R − δ/2 from each centre (a wall: the centre's distance to the plane)
  radius,         ///< the full radius R (LAMMPS pair gran/*, fix wall/gran)
};

/// The smallest bodies of a material pair, for the contact time.
template <Real T>
struct StepScale {
  T m_eff;    ///< effective mass of the lightest bodies (a wall: the particle's mass)
  T r_eff;    ///< effective radius of the smallest bodies (a wall: the particle's radius)
  T density;  ///< density of the first material
  T radius;   ///< smallest radius of the first material
};

/// Contact time and step limits of one material pair, from the normal slot.
template <Real T>
struct StepLimit {
  T contact_time = std::numeric_limits<T>::infinity();  ///< t_c, or the law's time scale
  T stable_step = std::numeric_limits<T>::infinity();   ///< Δt above this is refused
  T advised_step = std::numeric_limits<T>::infinity();  ///< Δt above this warns
  std::string rule;        ///< how advised_step follows from contact_time, e.g. "t_c/20"
  std::string resolution;  ///< what a larger step loses, e.g. "20 steps"
  std::string detail;      ///< the pair's values that set the limit
};

/// Base of a slot that has nothing to set (NoDamping, NoRolling, ...).
struct WithoutParameters {
  template <Real T>
  struct params {};
  template <Real T>
  using pair = params<T>;
  template <Real T>
  static pair<T> mix(const params<T>&, const params<T>&) {
    return {};
  }
  template <Real T>
  static void check(const params<T>&, int) {}
  template <Real T>
  static params<T> from(const Material<T>&) {
    return {};
  }
};

template <class S, Real T>
using slot_params_t = typename S::template params<T>;
template <class S, Real T>
using slot_pair_t = typename S::template pair<T>;

namespace detail {
template <class S, class T, int D>
struct history_of {
  using type = NoHistory;
};
template <class S, class T, int D>
requires requires { typename S::template history<T, D>; }
struct history_of<S, T, D> {
  using type = typename S::template history<T, D>;
};
}  // namespace detail

/// The per-contact history of slot S (NoHistory unless it declares history<T, D>).
template <class S, Real T, int D>
using slot_history_t = typename detail::history_of<S, T, D>::type;
template <class S, Real T, int D>
inline constexpr bool keeps_history = !std::is_same_v<slot_history_t<S, T, D>, NoHistory>;

/// The tangential slot's lever arm.
template <class S>
constexpr LeverArm lever_arm_of() {
  if constexpr (requires { S::lever_arm; })
    return S::lever_arm;
  else
    return LeverArm::contact_point;
}
/// Whether a damping slot clamps the total normal force at zero.
template <class S>
constexpr bool clamps_attraction() {
  if constexpr (requires { S::clamps_attraction; })
    return S::clamps_attraction;
  else
    return false;
}
/// Whether slot S reads its parameters from the flat dem::Material.
template <class S>
concept ReadsFlatMaterial = requires(const Material<double>& m) {
  { S::from(m) } -> std::same_as<slot_params_t<S, double>>;
};

namespace detail {
/// Sets a history to its state at the start of a contact.
template <class H>
inline void clear_history(H& h) {
  if constexpr (std::is_same_v<H, NoHistory>)
    return;
  else if constexpr (requires { h.setZero(); })
    h.setZero();
  else
    h = H{};
}

/// √(x y), exactly x for a like pair.
template <Real T>
inline T geometric_mean(T x, T y) {
  return x == y ? x : std::sqrt(x * y);
}

/// Rotates a history vector into the plane normal to n, keeping its length (as the contact
/// frame turns, the stored spring turns with it instead of shrinking; Luding 2008, eq. 17).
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
/// on slip the spring is reset so that it holds exactly the capped force (Luding 2008, eq. 20).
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

template <class S>
using params_d = slot_params_t<S, double>;
template <class S>
using pair_d = slot_pair_t<S, double>;
template <class S>
using history_d = slot_history_t<S, double, 3>;
}  // namespace detail

// ---------------------------------------------------------------- slot contracts
/// Every slot: parameters, a mixing rule and a check.
template <class S>
concept SlotParameters = requires {
  typename S::template params<double>;
  typename S::template pair<double>;
}
&&requires(const detail::params_d<S>& p) {
  { S::mix(p, p) } -> std::same_as<detail::pair_d<S>>;
  S::check(p, 0);
};

template <class N>
concept NormalModel = SlotParameters<N> && requires(const detail::pair_d<N>& p) {
  { N::force(p, 1.0, 1.0) } -> std::same_as<NormalForce<double>>;
  { N::energy(p, 1.0, 1.0) } -> std::convertible_to<double>;
  { N::exponent } -> std::convertible_to<double>;
};

template <class Dm>
concept DampingModel = SlotParameters<Dm> &&
    requires(const detail::pair_d<Dm>& p, const NormalForce<double>& f,
             const ContactKinematics<double, 3>& c) {
  { Dm::coefficient(p, f, c) } -> std::convertible_to<double>;
};

template <class Tg>
concept TangentialModel = SlotParameters<Tg> &&
    requires(const detail::pair_d<Tg>& p, const NormalContact<double>& nc,
             const ContactKinematics<double, 3>& c, detail::history_d<Tg>& h) {
  { Tg::force(p, nc, c, h) } -> std::same_as<Vec<double, 3>>;
};

/// Rolling and twisting slots: a couple on body i.
template <class R>
concept TorqueModel = SlotParameters<R> &&
    requires(const detail::pair_d<R>& p, const NormalContact<double>& nc,
             const ContactKinematics<double, 3>& c, detail::history_d<R>& h) {
  { R::torque(p, nc, c, h) } -> std::same_as<Ang<double, 3>>;
};

}  // namespace lbdem::dem
