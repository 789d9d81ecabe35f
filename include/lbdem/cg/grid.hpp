#pragma once
// The regular grid of CG cells. Resolved axes are split into cells of (nearly) the requested
// size, adjusted so that they tile the domain exactly; an unresolved axis is one cell spanning the
// whole domain. The grid is also the cell list through which particles and contacts are binned:
// each particle finds its cells by index arithmetic, so cost is O(particles + contacts + cells).
#include <array>
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::cg {

/// A point in D dimensions (the size is written so that D is deduced from the Grid argument).
template <int D>
using Point = std::array<double, static_cast<std::size_t>(D)>;

template <int D>
struct Grid {
  std::array<double, D> lo{}, hi{}, h{};
  std::array<index_t, D> n{};
  unsigned mask = 0;      ///< resolved axes
  unsigned periodic = 0;  ///< periodic axes (particles and contact lines wrap around)

  /// Domain [lo, hi]; resolved axes (mask) get cells of size close to `cell`.
  static Grid make(const std::array<double, D>& lo, const std::array<double, D>& hi, unsigned mask,
                   double cell) {
    Grid g;
    g.lo = lo;
    g.hi = hi;
    g.mask = mask;
    require(mask == 0 || (std::isfinite(cell) && cell > 0), "cg::Grid: cell size ", cell,
            " must be finite and > 0");
    for (int a = 0; a < D; ++a) {
      const double len = hi[a] - lo[a];
      require(std::isfinite(len) && len > 0, "cg::Grid: domain extent along axis ", a, " is [",
              lo[a], ", ", hi[a], "], it must have hi > lo");
      if (g.resolved(a)) {
        const double cells = std::round(len / cell);
        require(cells <= 1e8, "cg::Grid: ", cells, " cells along axis ", a,
                " is too many (cell size ", cell, ", extent ", len, ")");
        g.n[a] = std::max<index_t>(1, static_cast<index_t>(cells));
      } else {
        g.n[a] = 1;
      }
      g.h[a] = len / static_cast<double>(g.n[a]);
    }
    return g;
  }

  [[nodiscard]] bool resolved(int a) const { return ((mask >> a) & 1u) != 0; }
  [[nodiscard]] bool is_periodic(int a) const { return ((periodic >> a) & 1u) != 0; }
  [[nodiscard]] double length(int a) const { return hi[a] - lo[a]; }
  [[nodiscard]] index_t size() const {
    index_t s = 1;
    for (int a = 0; a < D; ++a) s *= n[a];
    return s;
  }
  [[nodiscard]] double cell_volume() const {
    double v = 1;
    for (int a = 0; a < D; ++a) v *= h[a];
    return v;
  }
  [[nodiscard]] index_t index(const std::array<index_t, D>& ijk) const {
    index_t c = 0;
    for (int a = D - 1; a >= 0; --a) c = c * n[a] + ijk[a];
    return c;
  }
  [[nodiscard]] std::array<index_t, D> cell(index_t c) const {
    std::array<index_t, D> ijk{};
    for (int a = 0; a < D; ++a) {
      ijk[a] = c % n[a];
      c /= n[a];
    }
    return ijk;
  }
  [[nodiscard]] double centre(int a, index_t i) const {
    return lo[a] + (static_cast<double>(i) + 0.5) * h[a];
  }
  /// Index along axis a of the cell containing coordinate x (may be outside 0..n-1).
  [[nodiscard]] index_t locate(int a, double x) const {
    return static_cast<index_t>(std::floor((x - lo[a]) / h[a]));
  }
  [[nodiscard]] index_t stride(int a) const {
    index_t s = 1;
    for (int b = 0; b < a; ++b) s *= n[b];
    return s;
  }
};

}  // namespace lbdem::cg
