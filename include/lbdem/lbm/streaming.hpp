#pragma once
// Streaming patterns, each fused with collision into one sweep. A pattern is a pair of offset
// tables per step parity p in {0, 1}: the kernel reads population i of cell x from
// base[read[i] + x] and writes it, post-collision, to base[write[i] + x]. One base pointer with
// integer offsets (not per-direction row pointers) keeps the inner x loop vectorizable.
//  - TwoGrid (pull, A/B): read array p at x - c_i, write array 1-p at x. Two copies of f.
//  - AA (Bailey et al. 2009, ICPP): one array. Even steps read f_i(x) and write it back to the
//    opposite slot of the same cell; odd steps read slot -i of x - c_i and write slot i of
//    x + c_i. Each cell's read set equals its write set, so the update is in place and moves
//    half the memory of two grids with the same arithmetic.
// The populations at time t of fluid cell x are always at base[read(p)[i] + x] once the boundary
// pass for the next parity p has run.
#include <concepts>

#include "lbdem/core/types.hpp"
#include "lbdem/lattice/concept.hpp"

namespace lbdem::lbm {

struct TwoGrid {
  static constexpr const char* name = "twogrid";
  static constexpr int arrays = 2;
  /// nb[i]: flat offset of c_i; S: length of one population array.
  template <lattice::Lattice L>
  static void offsets(int p, index_t S, const index_t* nb, index_t* rd, index_t* wr) {
    const index_t in = p * L::Q * S;
    const index_t out = (1 - p) * L::Q * S;
    for (int i = 0; i < L::Q; ++i) {
      rd[i] = in + i * S - nb[i];
      wr[i] = out + i * S;
    }
  }
};

struct AA {
  static constexpr const char* name = "aa";
  static constexpr int arrays = 1;
  template <lattice::Lattice L>
  static void offsets(int p, index_t S, const index_t* nb, index_t* rd, index_t* wr) {
    for (int i = 0; i < L::Q; ++i) {
      const int o = L::opposite[i];
      if (p == 0) {
        rd[i] = i * S;
        wr[i] = o * S;
      } else {
        rd[i] = o * S - nb[i];
        wr[i] = i * S + nb[i];
      }
    }
  }
};

/// A streaming pattern: a name, the number of population arrays, and offsets<L>(...).
template <class S>
concept StreamingPattern = requires(index_t* p) {
  { S::name } -> std::convertible_to<const char*>;
  { S::arrays } -> std::convertible_to<int>;
}
&&(S::arrays == 1 || S::arrays == 2);

}  // namespace lbdem::lbm
