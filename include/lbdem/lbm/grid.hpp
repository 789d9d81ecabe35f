#pragma once
// The cell grid: interior cells [0,n) per axis plus one ghost layer on each side, x fastest.
// A cell is a flat index into every population array; cell(x,y,z) and coords(cell) convert.
// In 2D there is no z axis and no z ghost layer (z is always 0).
#include <array>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::lbm {

template <int D>
class Grid {
  static_assert(D == 2 || D == 3, "lbdem::lbm::Grid: dimension must be 2 or 3");

 public:
  static constexpr index_t ghost = 1;
  /// Each population array starts on a 64-byte boundary for float and double.
  static constexpr index_t align_elems = 16;

  Grid() = default;
  explicit Grid(std::array<index_t, 3> n) : n_(n) {
    if constexpr (D == 2) n_[2] = 1;
    for (int a = 0; a < D; ++a)
      require(n_[a] >= 1, "grid size along axis ", a, " is ", n_[a], "; it must be >= 1");
    padded_ = {n_[0] + 2 * ghost, n_[1] + 2 * ghost, D == 3 ? n_[2] + 2 * ghost : 1};
    cells_ = padded_[0] * padded_[1] * padded_[2];
    stride_ = (cells_ + align_elems - 1) / align_elems * align_elems;
  }

  /// Interior size along axis a (z is 1 in 2D).
  [[nodiscard]] index_t size(int a) const { return n_[static_cast<std::size_t>(a)]; }
  [[nodiscard]] const std::array<index_t, 3>& sizes() const { return n_; }
  [[nodiscard]] index_t interior_cells() const { return n_[0] * n_[1] * n_[2]; }
  /// Cells including ghosts, and the padded length of one population array.
  [[nodiscard]] index_t padded_cells() const { return cells_; }
  [[nodiscard]] index_t stride() const { return stride_; }
  [[nodiscard]] index_t padded(int a) const { return padded_[static_cast<std::size_t>(a)]; }

  /// Flat index of cell (x, y, z); ghosts are x = -1 and x = n, etc.
  [[nodiscard]] index_t cell(index_t x, index_t y, index_t z = 0) const {
    const index_t gz = D == 3 ? ghost : 0;
    return ((z + gz) * padded_[1] + (y + ghost)) * padded_[0] + (x + ghost);
  }
  /// Inverse of cell(): interior coordinates (ghosts give -1 or n).
  [[nodiscard]] std::array<index_t, 3> coords(index_t cell) const {
    const index_t gz = D == 3 ? ghost : 0;
    const index_t x = cell % padded_[0];
    const index_t yz = cell / padded_[0];
    return {x - ghost, yz % padded_[1] - ghost, yz / padded_[1] - gz};
  }
  [[nodiscard]] bool interior(index_t x, index_t y, index_t z = 0) const {
    return x >= 0 && x < n_[0] && y >= 0 && y < n_[1] && z >= 0 && z < n_[2];
  }
  /// Flat offset of the neighbour in direction (cx, cy, cz).
  [[nodiscard]] index_t offset(int cx, int cy, int cz = 0) const {
    return (index_t(cz) * padded_[1] + cy) * padded_[0] + cx;
  }

 private:
  std::array<index_t, 3> n_{1, 1, 1};
  std::array<index_t, 3> padded_{1, 1, 1};
  index_t cells_ = 0;
  index_t stride_ = 0;
};

}  // namespace lbdem::lbm
