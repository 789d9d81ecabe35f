#pragma once
// The model struct a Solver is composed from: one type per slot (docs/design.md §3).
//
//   using M = solver::Model<double, lattice::D3Q19, lbm::BGK<lattice::D3Q19, double>, lbm::AA,
//                           dem::PaperLaw, coupling::PaperPsm>;
//   using Dry = solver::DryModel<double, 3, dem::PaperLaw>;           // no lattice at all
//   using Wet = solver::FluidModel<double, lattice::D2Q9, lbm::TRT<lattice::D2Q9, double>>;
//
// Any struct with the same member names is a model too (the concepts below check it).
#include <concepts>
#include <type_traits>

#include "lbdem/core/types.hpp"
#include "lbdem/coupling/none.hpp"
#include "lbdem/coupling/scheme.hpp"
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/forcing.hpp"
#include "lbdem/lbm/limiter.hpp"
#include "lbdem/lbm/streaming.hpp"
#include "lbdem/solver/step_order.hpp"

namespace lbdem::solver {

/// The lattice slot of a model without fluid.
struct NoLattice {};
/// The contact-law slot of a model without particles.
struct NoParticles {};

template <Real T, lattice::Lattice L, class Collision, class Streaming, class Law, class Coupling,
          class Forcing = lbm::GuoForce<T, L::D>>
struct Model {
  using real = T;
  using lattice = L;
  using collision = Collision;
  using streaming = Streaming;
  using forcing = Forcing;
  using contact_law = Law;
  using coupling = Coupling;
  static constexpr int dim = L::D;
};

template <Real T, int D, class Law>
struct DryModel {
  using real = T;
  using lattice = NoLattice;
  using contact_law = Law;
  using coupling = coupling::None;
  static constexpr int dim = D;
};

template <Real T, lattice::Lattice L, class Collision, class Streaming = lbm::AA,
          class Forcing = lbm::GuoForce<T, L::D>>
struct FluidModel {
  using real = T;
  using lattice = L;
  using collision = Collision;
  using streaming = Streaming;
  using forcing = Forcing;
  using contact_law = NoParticles;
  using coupling = coupling::None;
  static constexpr int dim = L::D;
};

template <class M>
concept SolverModel = requires {
  typename M::real;
  typename M::lattice;
  typename M::contact_law;
  typename M::coupling;
  { M::dim } -> std::convertible_to<int>;
}
&&Real<typename M::real> &&
    (M::dim == 2 || M::dim == 3) && coupling::CouplingScheme<typename M::coupling>;

namespace detail {
template <class M>
struct limiter_slot {
  using type = lbm::NoLimiter;
};
template <class M>
requires requires { typename M::limiter; }
struct limiter_slot<M> {
  using type = typename M::limiter;
};
template <class M>
struct step_order_slot {
  using type = SteppedTogether;
};
template <class M>
requires requires { typename M::step_order; }
struct step_order_slot<M> {
  using type = typename M::step_order;
};
}  // namespace detail

/// Optional slots, with their defaults when a model does not name them: the fluid's population
/// limiter (lbm::NoLimiter) and the step order (SteppedTogether).
template <class M>
using limiter_of = typename detail::limiter_slot<M>::type;
template <class M>
using step_order_of = typename detail::step_order_slot<M>::type;

template <class M>
inline constexpr bool has_fluid_v = !std::is_same_v<typename M::lattice, NoLattice>;
template <class M>
inline constexpr bool has_particles_v = !std::is_same_v<typename M::contact_law, NoParticles>;

}  // namespace lbdem::solver
