#pragma once
// The per-cell extension point of the fused collide-stream kernel, for coupling schemes
// (partially saturated / Noble-Torczynski PSM, momentum exchange) that must act between
// collision and the store. A hook with active == true is called once per fluid cell per step
// with a CellContext: the pre-collision populations, the post-collision ones (which it may
// overwrite), density, velocity, body force and the relaxation rate used. It runs inside the
// parallel sweep: it must be safe to call concurrently for distinct cells (write per-cell
// arrays and reduce afterwards, or use atomics). NoHook (active == false) compiles away and
// leaves the inner loop vectorizable.
//
// A hook may also classify cells, through `const std::uint8_t* cell_kinds() const` (one byte per
// padded cell, or nullptr for "all plain"): CellKind::plain cells take the vectorized update
// without the hook, CellKind::hooked cells the scalar update with it, CellKind::skipped cells are
// not updated at all (solid nodes of a bounce-back scheme, whose neighbours get their incoming
// populations from boundary links instead; coupling::BounceBackSkippingHook, while the default
// bounce-back hook lets the fluid sweep them as scratch). CellKind::replaced cells are hooked cells
// whose fluid collision the hook discards (a partially saturated cell fully covered by one
// particle, weight B = 1): the fluid skips the collision and hands the hook f_post = f_pre, which
// is what the hook's (1 − B)-weighted blend of the collision would leave. CellKind::listed cells
// are hooked cells that always take the scalar update with operator(), also from a hook that
// vectorizes the others (a partially saturated cell several particles cover). A hook without
// cell_kinds() is called for every cell.
#include <concepts>
#include <cstdint>

#include "lbdem/core/types.hpp"
#include "lbdem/lattice/concept.hpp"

namespace lbdem::lbm {

template <lattice::Lattice L, Real T>
struct CellContext {
  index_t cell;    ///< flat cell index (Grid::coords gives x, y, z)
  const T* f_pre;  ///< Q pre-collision populations (after streaming)
  T* f_post;       ///< Q post-collision populations; the hook may replace them
  T rho;           ///< density
  const T* u;      ///< D velocity components (Guo-shifted when a force acts)
  const T* force;  ///< D body-force components (zeros without forcing)
  T omega;         ///< shear relaxation rate used for this cell
};

enum class CellKind : std::uint8_t { plain = 0, hooked = 1, skipped = 2, replaced = 3, listed = 4 };

/// Whether hook H classifies cells (see above).
template <class H>
concept ClassifiesCells = requires(const H& h) {
  { h.cell_kinds() } -> std::convertible_to<const std::uint8_t*>;
};

/// Whether hook H updates its cells in the fluid's vector loop: `H::vectorized == true` and an
/// inline `h.cell(c, f_pre, f_post, rho, u, omega)` that reads and writes only per-cell arrays
/// indexed by c (no lists, no branches on data) and leaves a cell it does not cover as the
/// fluid's collision left it, selecting on its own per-cell data. Such a hook marks no cell
/// skipped. The fluid sweeps each row's whole span, from its first to its last non-plain cell
/// (widened to whole blocks of a cache line's cells from the run's start, so plain cells at the
/// ends too), in one vector loop with it (always colliding: a replaced cell's hook discards the
/// collision itself), and calls operator() only for listed cells, which cut the span. Spans rather
/// than stretches of covered cells, because a sphere's chord through a row is a few cells, shorter
/// than a vector: stretches alone ran mostly in the loop's scalar remainder.
template <class H, class L, class T>
concept VectorCellHook = H::active && requires {
  H::vectorized;
} && bool(H::vectorized) && requires(const H& h, index_t c, const T (&pre)[L::Q], T (&post)[L::Q],
                                     T rho, const T (&u)[L::D]) {
  h.cell(c, pre, post, rho, u, rho);
};

struct NoHook {
  static constexpr bool active = false;
};

template <class H, class L, class T>
concept CellHook = requires {
  { H::active } -> std::convertible_to<bool>;
}
&&(!H::active || requires(H & h, const CellContext<L, T>& ctx) { h(ctx); });

}  // namespace lbdem::lbm
