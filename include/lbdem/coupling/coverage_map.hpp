#pragma once
// Which cells each particle covers, and by how much: the solid-fraction map of the partially
// saturated method. Only the cells inside a particle's reach are touched (never a full-grid sweep),
// and two views are kept:
//   - per particle: its (cell, ε) entries, for forces and torques;
//   - per cell: a linked list through the entries of every particle that covers it, for the
//     collision step, which must sum over several particles in one cell.
// Storage is reused between builds: no allocation once the capacity has grown to the scene.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/coupling/coverage.hpp"

namespace lbdem::coupling {

/// Grid the map refers to: `extent` cells per axis, centred at the integer coordinates (lattice
/// units), x fastest. `pad` layers of cells that the map never covers surround them on each side
/// (0 by default): cell (x, y[, z]) has index (x + p_x) + n_x·((y + p_y) + n_y·(z + p_z)), n_a =
/// extent_a + 2 p_a. With the fluid's ghost layer as `pad` the map's cell indices are the fluid's
/// own, so no conversion is needed between the two.
template <int D>
struct CellGrid {
  static_assert(D == 2 || D == 3, "CellGrid: dimension must be 2 or 3");
  std::array<index_t, D> extent{};
  std::array<bool, D> periodic{};
  std::array<index_t, D> pad{};

  [[nodiscard]] index_t cell_count() const {
    index_t n = 1;
    for (int a = 0; a < D; ++a) n *= extent[a] + 2 * pad[a];
    return n;
  }
  [[nodiscard]] index_t index(const std::array<index_t, D>& x) const {
    index_t id = x[D - 1] + pad[D - 1];
    for (int a = D - 2; a >= 0; --a) id = id * (extent[a] + 2 * pad[a]) + x[a] + pad[a];
    return id;
  }
};

// clang 14 reports the row-coverage `omp simd` loops (EdgeLength::coverage_row) as failed requests
// where they are inlined into fill() and build(): a missed optimization, not an error.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
template <Real T, int D, class Estimator = PlaneCut>
requires CoverageEstimator<Estimator, T, D>
class CoverageMap {
 public:
  struct Entry {
    index_t cell;
    std::int32_t particle;
    T eps;
  };

  explicit CoverageMap(CellGrid<D> grid, Estimator estimator = {})
      : grid_(grid), estimator_(estimator) {
    for (int a = 0; a < D; ++a) {
      require(grid.extent[a] > 0, "CoverageMap: grid extent along axis ", a, " is ", grid.extent[a],
              ", must be > 0");
      require(grid.pad[a] >= 0, "CoverageMap: grid padding along axis ", a, " is ", grid.pad[a],
              ", must be >= 0");
    }
    head_.assign(static_cast<std::size_t>(grid_.cell_count()), -1);
  }

  /// Rebuilds the map. centres and radii in lattice units (cell size 1).
  void build(std::span<const Vec<T, D>> centres, std::span<const T> radii) {
    require(centres.size() == radii.size(), "CoverageMap::build: ", centres.size(), " centres but ",
            radii.size(), " radii");
    const auto np = static_cast<index_t>(centres.size());
    for (index_t c : covered_) head_[static_cast<std::size_t>(c)] = -1;
    covered_.clear();
    // Upper bound of entries per particle from its bounding box, then fill in parallel.
    begin_.resize(static_cast<std::size_t>(np) + 1);
    count_.resize(static_cast<std::size_t>(np));
    shapes_.resize(static_cast<std::size_t>(np));
    begin_[0] = 0;
    for (index_t p = 0; p < np; ++p) {
      const T r = radii[static_cast<std::size_t>(p)];
      require(r > T(0) && std::isfinite(r), "CoverageMap::build: particle ", p, " has radius ", r,
              " cells, must be positive and finite");
      const auto& c = centres[static_cast<std::size_t>(p)];
      require(c.allFinite(), "CoverageMap::build: particle ", p, " has a non-finite centre");
      shapes_[static_cast<std::size_t>(p)] = estimator_.template prepare<T, D>(r);
      const T reach = estimator_.template reach<T, D>(shapes_[static_cast<std::size_t>(p)]);
      index_t box = 1;
      for (int a = 0; a < D; ++a) box *= 2 * static_cast<index_t>(std::ceil(reach)) + 2;
      begin_[static_cast<std::size_t>(p) + 1] = begin_[static_cast<std::size_t>(p)] + box;
    }
    entries_.resize(static_cast<std::size_t>(begin_.back()));
    offsets_.resize(entries_.size());
    parallel_for_work(np, begin_.back(),
                      [&](index_t p) { fill(p, centres[static_cast<std::size_t>(p)]); });
    // Serial linking in particle order keeps the per-cell sums deterministic.
    next_.resize(entries_.size());
    for (index_t p = 0; p < np; ++p) {
      const index_t b = begin_[static_cast<std::size_t>(p)];
      for (index_t k = b; k < b + count_[static_cast<std::size_t>(p)]; ++k) {
        const auto cell = static_cast<std::size_t>(entries_[static_cast<std::size_t>(k)].cell);
        if (head_[cell] < 0) covered_.push_back(static_cast<index_t>(cell));
        next_[static_cast<std::size_t>(k)] = head_[cell];
        head_[cell] = k;
      }
    }
  }

  [[nodiscard]] const CellGrid<D>& grid() const { return grid_; }
  [[nodiscard]] index_t particle_count() const { return static_cast<index_t>(count_.size()); }

  /// The (cell, ε) entries of particle p.
  [[nodiscard]] std::span<const Entry> cells_of(index_t p) const {
    const auto b = static_cast<std::size_t>(begin_[static_cast<std::size_t>(p)]);
    return {entries_.data() + b, static_cast<std::size_t>(count_[static_cast<std::size_t>(p)])};
  }
  /// Every cell covered by at least one particle, each once.
  [[nodiscard]] std::span<const index_t> covered_cells() const { return covered_; }
  /// First entry covering `cell` (−1 if none); follow with next_entry.
  [[nodiscard]] index_t first_entry(index_t cell) const {
    return head_[static_cast<std::size_t>(cell)];
  }
  [[nodiscard]] index_t next_entry(index_t k) const { return next_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const Entry& entry(index_t k) const {
    return entries_[static_cast<std::size_t>(k)];
  }
  /// Global index of particle p's first entry: cells_of(p)[j] is entry(entry_begin(p) + j).
  [[nodiscard]] index_t entry_begin(index_t p) const { return begin_[static_cast<std::size_t>(p)]; }
  /// Cell centre − particle centre of entry k, unwrapped (the image of the cell the particle
  /// covers): the branch vector for forces and torques, no minimum image needed.
  [[nodiscard]] const Vec<T, D>& offset(index_t k) const {
    return offsets_[static_cast<std::size_t>(k)];
  }
  /// Size of the entry index space (for per-entry arrays indexed like entry(k)).
  [[nodiscard]] index_t entry_capacity() const { return static_cast<index_t>(entries_.size()); }

  /// Σ ε over the cells of particle p: its volume in cell volumes, as the map sees it.
  [[nodiscard]] T covered_volume(index_t p) const {
    T s = 0;
    for (const auto& e : cells_of(p)) s += e.eps;
    return s;
  }
  /// Σ ε over every particle covering `cell`, not capped at 1.
  [[nodiscard]] T cell_coverage(index_t cell) const {
    T s = 0;
    for (index_t k = first_entry(cell); k >= 0; k = next_entry(k)) s += entry(k).eps;
    return s;
  }

 private:
  using Shape = typename Estimator::template Shape<T>;

  void fill(index_t p, const Vec<T, D>& centre) {
    const Shape& shape = shapes_[static_cast<std::size_t>(p)];
    const T reach = estimator_.template reach<T, D>(shape);
    std::array<index_t, D> lo{}, hi{};
    for (int a = 0; a < D; ++a) {
      lo[a] = static_cast<index_t>(std::ceil(centre[a] - reach));
      hi[a] = static_cast<index_t>(std::floor(centre[a] + reach));
      if (!grid_.periodic[a]) {  // cells outside a closed axis do not exist
        lo[a] = std::max<index_t>(lo[a], 0);
        hi[a] = std::min<index_t>(hi[a], grid_.extent[a] - 1);
      }
    }
    index_t k = begin_[static_cast<std::size_t>(p)];
    if (!box_nonempty(lo, hi)) {
      count_[static_cast<std::size_t>(p)] = 0;
      return;
    }
    // Odometer over the rows (axes 1..D-1); along x only the chord of a ball outside which ε is
    // zero for every estimator (the box corners are about half the box in 3D). `reach` bounds
    // each axis offset; estimators that test cell edges or sub-cell points (EdgeLength,
    // SubcellSampling) reach √D/2 − ½ further along a diagonal, hence the margin.
    std::array<index_t, D> x = lo;
    const T ball = reach + T(0.5) * std::sqrt(T(D)) - T(0.5);
    const T reach2 = ball * ball;
    while (true) {
      T perp2 = 0;
      for (int a = 1; a < D; ++a) {
        const T d = T(x[a]) - centre[a];
        perp2 += d * d;
      }
      if (perp2 < reach2) {
        const T half = std::sqrt(reach2 - perp2);
        const index_t x0 = std::max(lo[0], static_cast<index_t>(std::ceil(centre[0] - half)));
        const index_t x1 = std::min(hi[0], static_cast<index_t>(std::floor(centre[0] + half)));
        Vec<T, D> rel;
        std::array<index_t, D> wrapped{};
        for (int a = 1; a < D; ++a) {
          rel[a] = T(x[a]) - centre[a];
          const index_t n = grid_.extent[a];
          wrapped[a] = wrap(x[a], n);
        }
        const index_t nx = grid_.extent[0];
        const auto add = [&](index_t xx, T eps) {
          if (eps <= T(0)) return;
          wrapped[0] = wrap(xx, nx);
          // Component by component: copying `rel` whole after writing rel[0] made a wide load
          // of a just-stored narrow value, a store-forwarding stall that cost a third of fill().
          auto& off = offsets_[static_cast<std::size_t>(k)];
          off[0] = T(xx) - centre[0];
          for (int a = 1; a < D; ++a) off[a] = rel[a];
          entries_[static_cast<std::size_t>(k++)] = {grid_.index(wrapped),
                                                     static_cast<std::int32_t>(p), eps};
        };
        if constexpr (RowCoverage<Estimator, T, D>) {
          // The row in pieces of at most `row` cells, ε of a piece in one call.
          constexpr index_t row = 256;
          T eps[row], planes[row + 1];
          for (index_t a0 = x0; a0 <= x1; a0 += row) {
            const index_t m = std::min(row, x1 - a0 + 1);
            rel[0] = T(a0) - centre[0];
            estimator_.template coverage_row<T, D>(shape, rel, m, planes, eps);
            for (index_t j = 0; j < m; ++j) add(a0 + j, eps[j]);
          }
        } else {
          for (index_t xx = x0; xx <= x1; ++xx) {
            rel[0] = T(xx) - centre[0];
            add(xx, estimator_.template coverage<T, D>(shape, rel));
          }
        }
      }
      int a = 1;  // next row
      while (a < D && ++x[a] > hi[a]) x[a] = lo[a], ++a;
      if (a == D) break;
    }
    count_[static_cast<std::size_t>(p)] = k - begin_[static_cast<std::size_t>(p)];
  }

  /// x modulo n in [0, n): one compare and add within a period of the domain (every cell of a
  /// particle no larger than the domain), the division only beyond.
  static index_t wrap(index_t x, index_t n) {
    if (x >= 0 && x < n) return x;
    if (x < 0 && x >= -n) return x + n;
    if (x >= n && x < 2 * n) return x - n;
    return ((x % n) + n) % n;
  }

  static bool box_nonempty(const std::array<index_t, D>& lo, const std::array<index_t, D>& hi) {
    for (int a = 0; a < D; ++a)
      if (lo[a] > hi[a]) return false;
    return true;
  }

  CellGrid<D> grid_;
  Estimator estimator_;
  std::vector<index_t> begin_, count_, next_, head_, covered_;
  std::vector<Shape> shapes_;
  std::vector<Entry> entries_;
  std::vector<Vec<T, D>> offsets_;
};
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

}  // namespace lbdem::coupling
