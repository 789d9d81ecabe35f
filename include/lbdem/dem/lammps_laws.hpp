#pragma once
// The contact laws of LAMMPS `pair_style gran/hooke/history` and `gran/hertz/history` (with
// `fix wall/gran` for walls), as named laws, and their coefficients as pair_style takes them:
//
//   pair_style gran/hooke/history  Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]
//   F = (k_n δ − m* γ_n v_n) n − (k_t ξ + m* γ_t v_t)                     (LammpsGranHookeHistory)
//   F = √(R* δ) [(k_n δ − m* γ_n v_n) n − (k_t ξ + m* γ_t v_t)]            (LammpsGranHertzHistory)
//
// with |F_t| ≤ xmu |F_n| (F_n with its dashpot), the slip velocity and torque at the full radii,
// ξ projected (not rotated) into the tangent plane, Kt = NULL → 2/7 Kn, gamma_t = NULL → γ_n/2,
// dampflag 0 → no tangential dashpot, limit_damping → the total normal force never pulls
// (LAMMPS doc/src/pair_gran.rst and src/GRANULAR/pair_gran_{hooke,hertz}_history.cpp). The gran/*
// styles have one coefficient set for all atom types; a lbdem material per type, mixed by
// geometric means (the Hooke k_n: 2 k1 k2 / (k1 + k2)), gives the same set for a like pair.
//
//   using Law = dem::LammpsGranHookeHistory;
//   dem::System<dem::Model<double, 3, Law>> sys(box);
//   dem::lammps::GranCoefficients<double> c{.kn = 2e5, .gamma_n = 50, .xmu = 0.5};
//   const int id = sys.add_material(dem::lammps::gran_material<Law>(c, 2500.0));
#include <optional>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact/hertz_kn.hpp"
#include "lbdem/dem/contact/hooke.hpp"
#include "lbdem/dem/contact/mass_velocity_damping.hpp"
#include "lbdem/dem/contact/no_attraction.hpp"
#include "lbdem/dem/contact/none.hpp"
#include "lbdem/dem/contact/shear_history.hpp"
#include "lbdem/dem/contact/viscoelastic_damping.hpp"
#include "lbdem/dem/contact_law.hpp"

namespace lbdem::dem {

/// LAMMPS pair gran/hooke/history.
using LammpsGranHookeHistory = ContactLaw<Hooke, MassVelocityDamping, ShearHistory, NoRolling>;
/// LAMMPS pair gran/hooke/history ... limit_damping.
using LammpsGranHookeHistoryLimitDamping =
    ContactLaw<Hooke, NoAttraction<MassVelocityDamping>, ShearHistory, NoRolling>;
/// LAMMPS pair gran/hertz/history.
using LammpsGranHertzHistory =
    ContactLaw<HertzKn, ViscoelasticDamping, HertzShearHistory, NoRolling>;
/// LAMMPS pair gran/hertz/history ... limit_damping.
using LammpsGranHertzHistoryLimitDamping =
    ContactLaw<HertzKn, NoAttraction<ViscoelasticDamping>, HertzShearHistory, NoRolling>;

namespace lammps {

/// The arguments of `pair_style gran/... Kn Kt gamma_n gamma_t xmu dampflag`, in the units of the
/// style (Hooke: Kn, Kt in force/distance, γ in 1/time; Hertz: Kn, Kt in pressure, γ in
/// 1/(time distance)); std::nullopt is LAMMPS's NULL.
template <Real T>
struct GranCoefficients {
  T kn = T(0);
  std::optional<T> kt{};  ///< NULL: 2/7 Kn
  T gamma_n = T(0);
  std::optional<T> gamma_t{};  ///< NULL: gamma_n / 2
  T xmu = T(0);
  int dampflag = 1;  ///< 0: no tangential dashpot (gamma_t = 0)
};

/// The material of one of the LAMMPS gran laws above with these coefficients, refused (with the
/// value and range) where LAMMPS refuses them.
template <class Law, Real T>
MaterialOf<Law, T> gran_material(const GranCoefficients<T>& c, T density) {
  static_assert(
      requires(MaterialOf<Law, T> m) {
        m.normal.stiffness;
        m.damping.gamma_n;
        m.tangential.stiffness;
        m.tangential.damping;
        m.tangential.friction;
      },
      "lbdem::dem::lammps::gran_material: Law must be one of the LAMMPS gran laws "
      "(LammpsGranHookeHistory, LammpsGranHertzHistory and their LimitDamping variants)");
  const T kt = c.kt ? *c.kt : c.kn * T(2) / T(7);
  T gamma_t = c.gamma_t ? *c.gamma_t : T(0.5) * c.gamma_n;
  require(c.dampflag == 0 || c.dampflag == 1, "pair_style gran: dampflag = ", c.dampflag,
          " must be 0 or 1");
  if (c.dampflag == 0) gamma_t = T(0);
  require(c.kn >= 0 && kt >= 0 && c.gamma_n >= 0 && gamma_t >= 0, "pair_style gran: Kn = ", c.kn,
          ", Kt = ", kt, ", gamma_n = ", c.gamma_n, ", gamma_t = ", gamma_t, " must be >= 0");
  require(c.xmu >= 0 && c.xmu <= T(1e4), "pair_style gran: xmu = ", c.xmu, " must be in [0, 1e4]");
  MaterialOf<Law, T> m;
  m.density = density;
  m.normal.stiffness = c.kn;
  m.damping.gamma_n = c.gamma_n;
  m.tangential.stiffness = kt;
  m.tangential.damping = gamma_t;
  m.tangential.friction = c.xmu;
  return m;
}

}  // namespace lammps
}  // namespace lbdem::dem
