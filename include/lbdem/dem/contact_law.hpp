#pragma once
// A contact law: five compile-time slots after LAMMPS `pair granular` (normal, damping,
// tangential, rolling, twisting; contracts in dem/contact/slot.hpp), and the named laws.
//
//   using law = ContactLaw<Hooke, RestitutionDamping, LinearHistory, NoRolling>;  // = PaperLaw
//
// Each slot owns its parameters, its mixing rule and its history; the law composes them into one
// material record (MaterialOf<Law, T>: density and one parameter block per slot), one
// precomputed pair record per material pair, and one evaluation per contact:
//   F_el, k = normal.force(δ, R*);  η_n = damping.coefficient;  F_n = F_el − η_n v_n
//   (clamped at 0 if the damping slot says so);  F_t = tangential.force;
//   couple = rolling.torque + twisting.torque.
// The slot functions are inline statics: no virtual call, no allocation per contact.
#include <algorithm>
#include <type_traits>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact/hertz.hpp"
#include "lbdem/dem/contact/hertz_kn.hpp"
#include "lbdem/dem/contact/hooke.hpp"
#include "lbdem/dem/contact/linear_history.hpp"
#include "lbdem/dem/contact/mass_velocity_damping.hpp"
#include "lbdem/dem/contact/mindlin.hpp"
#include "lbdem/dem/contact/no_attraction.hpp"
#include "lbdem/dem/contact/none.hpp"
#include "lbdem/dem/contact/restitution_damping.hpp"
#include "lbdem/dem/contact/sds_rolling.hpp"
#include "lbdem/dem/contact/sds_twisting.hpp"
#include "lbdem/dem/contact/shear_history.hpp"
#include "lbdem/dem/contact/slot.hpp"
#include "lbdem/dem/contact/tsuji_damping.hpp"
#include "lbdem/dem/contact/viscoelastic_damping.hpp"
#include "lbdem/dem/material.hpp"
#include "lbdem/dem/vector_ops.hpp"

namespace lbdem::dem {

namespace detail {
template <class Damping, class Normal>
consteval bool damping_fits() {
  if constexpr (requires { Damping::template fits<Normal>(); })
    return Damping::template fits<Normal>();
  else
    return true;
}
}  // namespace detail

template <class Normal, class Damping, class Tangential, class Rolling, class Twisting = NoTwisting>
struct ContactLaw {
  static_assert(SlotParameters<Normal> && SlotParameters<Damping> && SlotParameters<Tangential> &&
                    SlotParameters<Rolling> && SlotParameters<Twisting>,
                "lbdem::dem::ContactLaw: every slot must declare its parameters as nested "
                "templates params<T> and pair<T>, the mixing rule `static pair<T> mix(const "
                "params<T>&, const params<T>&)` and `static void check(const params<T>&, int "
                "material_id)` (or derive from WithoutParameters), as in dem/contact/hooke.hpp");
  static_assert(NormalModel<Normal>,
                "lbdem::dem::ContactLaw: the first (normal) slot must compute the elastic "
                "force with `static NormalForce<T> force(const pair<T>&, T delta, T r_eff)`, its "
                "`energy(pair, delta, r_eff)` and `static constexpr double exponent`, e.g. Hooke "
                "or Hertz");
  static_assert(DampingModel<Damping>,
                "lbdem::dem::ContactLaw: the second (damping) slot must give the dashpot with "
                "`static T coefficient(const pair<T>&, const NormalForce<T>&, const "
                "ContactKinematics<T, D>&)`, e.g. RestitutionDamping, TsujiDamping or NoDamping");
  static_assert(TangentialModel<Tangential>,
                "lbdem::dem::ContactLaw: the third (tangential) slot must give the force on body "
                "i with `static Vec<T, D> force(const pair<T>&, const NormalContact<T>&, const "
                "ContactKinematics<T, D>&, history<T, D>&)`, e.g. LinearHistory, Mindlin or "
                "NoTangential");
  static_assert(TorqueModel<Rolling>,
                "lbdem::dem::ContactLaw: the fourth (rolling) slot must give the couple on body "
                "i with `static Ang<T, D> torque(const pair<T>&, const NormalContact<T>&, const "
                "ContactKinematics<T, D>&, history<T, D>&)`, e.g. SDSRolling or NoRolling");
  static_assert(TorqueModel<Twisting>,
                "lbdem::dem::ContactLaw: the fifth (twisting) slot must give the couple on body "
                "i with `static Ang<T, D> torque(const pair<T>&, const NormalContact<T>&, const "
                "ContactKinematics<T, D>&, history<T, D>&)`, e.g. SDSTwisting or NoTwisting");
  static_assert(detail::damping_fits<Damping, Normal>());

  using normal = Normal;
  using damping = Damping;
  using tangential = Tangential;
  using rolling = Rolling;
  using twisting = Twisting;
  static constexpr LeverArm lever_arm = lever_arm_of<Tangential>();
  static constexpr bool clamps_attraction = dem::clamps_attraction<Damping>();
  /// Whether every slot reads its parameters from the flat dem::Material.
  static constexpr bool reads_flat_material =
      ReadsFlatMaterial<Normal> && ReadsFlatMaterial<Damping> && ReadsFlatMaterial<Tangential> &&
      ReadsFlatMaterial<Rolling> && ReadsFlatMaterial<Twisting>;

  /// The parameters of one material: its density and one block per slot.
  template <Real T>
  struct material {
    T density = T(2500);  ///< kg/m³ (2D: mass per unit thickness = ρ π r²)
    slot_params_t<Normal, T> normal{};
    slot_params_t<Damping, T> damping{};
    slot_params_t<Tangential, T> tangential{};
    slot_params_t<Rolling, T> rolling{};
    slot_params_t<Twisting, T> twisting{};
  };
  /// The mixed parameters of one material pair.
  template <Real T>
  struct pair {
    slot_pair_t<Normal, T> normal;
    [[no_unique_address]] slot_pair_t<Damping, T> damping;
    [[no_unique_address]] slot_pair_t<Tangential, T> tangential;
    [[no_unique_address]] slot_pair_t<Rolling, T> rolling;
    [[no_unique_address]] slot_pair_t<Twisting, T> twisting;
  };
  /// The per-contact histories of the slots (NoHistory where a slot keeps none).
  template <Real T, int D>
  using tangential_history = slot_history_t<Tangential, T, D>;
  template <Real T, int D>
  using rolling_history = slot_history_t<Rolling, T, D>;
  template <Real T, int D>
  using twisting_history = slot_history_t<Twisting, T, D>;

  /// The law's material read from the flat record (every slot must read it).
  template <Real T>
  static material<T> from(const Material<T>& m) {
    static_assert(reads_flat_material,
                  "lbdem::dem::ContactLaw::from(dem::Material): a slot of this law has no "
                  "`static params<T> from(const Material<T>&)` (a slot defined outside lbdem "
                  "reads only its own parameters); give a dem::MaterialOf<Law, T> with each "
                  "slot's parameter block instead");
    material<T> r;
    r.density = m.density;
    r.normal = Normal::from(m), r.damping = Damping::from(m);
    r.tangential = Tangential::from(m), r.rolling = Rolling::from(m);
    r.twisting = Twisting::from(m);
    return r;
  }
  /// Refuses a bad material (InputError naming the value and the allowed range).
  template <Real T>
  static void check(const material<T>& m, int id) {
    require(m.density > 0 && std::isfinite(m.density), "material ", id, ": density = ", m.density,
            " must be finite and > 0");
    Normal::check(m.normal, id), Damping::check(m.damping, id);
    Tangential::check(m.tangential, id), Rolling::check(m.rolling, id);
    Twisting::check(m.twisting, id);
  }
  /// Each slot's mixing rule.
  template <Real T>
  static pair<T> mix(const material<T>& a, const material<T>& b) {
    return {Normal::mix(a.normal, b.normal), Damping::mix(a.damping, b.damping),
            Tangential::mix(a.tangential, b.tangential), Rolling::mix(a.rolling, b.rolling),
            Twisting::mix(a.twisting, b.twisting)};
  }
  /// Contact time and step limits of a material pair (the normal slot's).
  template <Real T>
  static StepLimit<T> step_limit(const pair<T>& p, const material<T>& first,
                                 const StepScale<T>& s) {
    return Normal::template step_limit<Damping>(p.normal, first.normal, p.damping, s);
  }

  /// Forces of one contact; ht, hr, hw are its tangential, rolling and twisting histories.
  template <Real T, int D>
  static ContactResult<T, D> evaluate(const pair<T>& p, const ContactKinematics<T, D>& c,
                                      tangential_history<T, D>& ht, rolling_history<T, D>& hr,
                                      twisting_history<T, D>& hw) {
    ContactResult<T, D> r;
    const NormalForce<T> el = Normal::force(p.normal, c.delta, c.r_eff);
    const T eta = Damping::coefficient(p.damping, el, c);
    const T vn = c.v_rel.dot(c.n);
    r.fn = el.force - eta * vn;
    if constexpr (clamps_attraction) r.fn = std::max(r.fn, T(0));
    const NormalContact<T> nc{el.stiffness, eta, vn, r.fn};
    r.ft = Tangential::force(p.tangential, nc, c, ht);
    r.couple = Rolling::torque(p.rolling, nc, c, hr);
    if constexpr (!std::is_same_v<Twisting, NoTwisting>)
      r.couple += Twisting::torque(p.twisting, nc, c, hw);
    return r;
  }
};

/// The material of a law: density and one parameter block per slot.
template <class Law, Real T>
using MaterialOf = typename Law::template material<T>;
/// The precomputed parameters of one material pair of a law.
template <class Law, Real T>
using PairOf = typename Law::template pair<T>;

/// The paper's law (Ge et al. 2024, MechSys): Hooke + restitution damping + Coulomb-capped
/// linear tangential spring; with Material::friction = 0.28.
using PaperLaw = ContactLaw<Hooke, RestitutionDamping, LinearHistory, NoRolling>;
/// Hertz–Mindlin with Tsuji damping and no attraction (Chung & Ooi 2011 benchmarks).
using HertzMindlin = ContactLaw<Hertz, NoAttraction<TsujiDamping>, Mindlin, NoRolling>;

}  // namespace lbdem::dem
