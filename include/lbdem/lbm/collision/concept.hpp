#pragma once
// The CollisionOperator concept. An operator relaxes one cell's populations in place:
//   c.collide<Forced>(f, rho, u, F, omega)
// f: the Q pre-collision populations (post-collision on return); rho, u: the cell's density and
// velocity (u already includes the Guo half-force shift); F: the body force (read only when
// Forced); omega: the shear relaxation rate 1/tau to use (c.omega() normally; an LES wrapper
// passes a per-cell value). Operators validate their parameters on construction.
#include <concepts>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/lattice/concept.hpp"

namespace lbdem::lbm {

template <class C, class L, class T>
concept CollisionOperator = lattice::Lattice<L> && Real<T> &&
    requires(const C& c, T (&f)[L::Q], T rho, const T (&u)[L::D], const T (&F)[L::D], T omega) {
  { c.omega() } -> std::convertible_to<T>;
  { c.tau() } -> std::convertible_to<T>;
  c.template collide<false>(f, rho, u, F, omega);
  c.template collide<true>(f, rho, u, F, omega);
  { C::name } -> std::convertible_to<const char*>;
};

namespace detail {
/// The check every operator shares: a positive viscosity nu = cs^2 (tau - 1/2).
inline void require_valid_tau(double tau) {
  require(tau > 0.5, "relaxation time tau = ", tau,
          " must be > 1/2 (the viscosity nu = (tau - 1/2)/3 must be positive)");
}
}  // namespace detail

}  // namespace lbdem::lbm
