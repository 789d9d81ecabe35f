#pragma once
// The contract between a coupling scheme and the solver: what a new scheme provides, in one file.
//
// A scheme is a model slot C with
//   static constexpr bool couples;                    false: no exchange (coupling::None)
//   template <Lattice L, Real T> using state = S;     when couples: the state the solver holds
//   static constexpr const char* name;
// and its state S (lattice units throughout: cell (0,0[,0]) centred at the origin, velocities in
// cells per step, ω in radians per step, forces in lattice units) with
//   S(const lbm::Grid<D>& fluid_grid, std::array<bool, D> periodic)
//   void map(span<const Vec> centres, span<const T> radii, span<const Vec> velocities,
//            span<const Ang> omegas);                 each step, before the fluid step
//   H hook() const;                                   the fluid's cell hook (lbm/hook.hpp)
//   const Vec& force(index_t p) const;  const Ang& torque(index_t p) const;   after the step
// and optionally
//   void prepare(Fluid&);   after map(), before the fluid step (e.g. bounce-back's refill)
//   void finish(Fluid&);    after the fluid step (e.g. bounce-back's surface links)
//   void reduce();          after the fluid step (e.g. the PSM's per-cell force sums)
//   static void check(const CouplingContext&);   at the solver's initialize(): refuse (throw
//                           InputError) a regime the scheme cannot run, with the reason, or warn.
//   void save(io::CheckpointWriter&, std::string_view prefix) const;
//   void load(const io::CheckpointReader&, std::string_view prefix);
//                           the state carried from one step to the next (e.g. bounce-back's
//                           incremental marking), for the solver's bitwise restart; a scheme
//                           whose map() rebuilds all of its state (the PSM) needs neither.
// The solver calls exactly these, in this order, and names no scheme.
#include <array>
#include <concepts>
#include <span>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/vector_ops.hpp"
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/grid.hpp"

namespace lbdem::coupling {

/// What the solver knows about a run when it asks a scheme whether it can run it.
struct CouplingContext {
  int dim = 3;
  double tau = 1;                        ///< base relaxation time
  const char* collision = "";            ///< the fluid collision operator's name
  bool limiter = false;                  ///< whether the fluid limits populations (MechSys α)
  bool previous_solid_velocity = false;  ///< u_s from the previous step (SolidVelocity::previous)
  double min_density_ratio = 0;          ///< smallest ρ_s/ρ_f among free particles (∞: none)
  double min_cells_per_diameter = 0;     ///< of the smallest free particle, as the fluid sees it
  double added_mass_coefficient = 0;     ///< virtual mass C_m (0: none)
  bool free_particles = false;           ///< whether any particle moves
  bool allow_unstable = false;           ///< the user asked to run a refused regime anyway
};

template <class C>
concept CouplingScheme = requires {
  { C::couples } -> std::convertible_to<bool>;
  { C::name } -> std::convertible_to<const char*>;
};

/// The state of a scheme for lattice L and real type T, as the solver drives it.
template <class S, class L, class T>
concept CouplingState = lattice::Lattice<L> &&
    requires(S& s, const S& cs, std::span<const Vec<T, L::D>> x, std::span<const T> r,
             std::span<const dem::Ang<T, L::D>> w, index_t p) {
  s.map(x, r, x, w);
  cs.hook();
  { cs.force(p) } -> std::convertible_to<Vec<T, L::D>>;
  { cs.torque(p) } -> std::convertible_to<dem::Ang<T, L::D>>;
};

/// Whether scheme C checks the regime it is asked to run (a static check(CouplingContext)).
template <class C>
concept ChecksRegime = requires(const CouplingContext& c) {
  C::check(c);
};

}  // namespace lbdem::coupling
