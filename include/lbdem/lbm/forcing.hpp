#pragma once
// Forcing schemes: where the body force per cell comes from. The Guo (2002) source term itself
// lives in equilibrium.hpp and is applied by the collision operator (it must be split like the
// operator's rates).
//  - NoForce: nothing is compiled in.
//  - GuoForce: one uniform body force (e.g. gravity or a pressure gradient), set at run time.
//  - GuoForceField: a uniform part plus a per-cell SoA field (one array per axis, indexed by
//    cell), e.g. for forces a coupling scheme spreads onto the grid.
#include <array>
#include <concepts>

#include "lbdem/core/types.hpp"
#include "lbdem/lbm/unroll.hpp"

namespace lbdem::lbm {

struct NoForce {
  static constexpr bool active = false;
  template <Real T, int D>
  LBDEM_LBM_INLINE void force(index_t /*cell*/, T (&F)[D]) const {
    for (int a = 0; a < D; ++a) F[a] = 0;
  }
};

template <Real T, int D>
struct GuoForce {
  static constexpr bool active = true;
  std::array<T, D> value{};
  LBDEM_LBM_INLINE void force(index_t /*cell*/, T (&F)[D]) const {
    for (int a = 0; a < D; ++a) F[a] = value[static_cast<std::size_t>(a)];
  }
};

template <Real T, int D>
struct GuoForceField {
  static constexpr bool active = true;
  std::array<T, D> value{};
  std::array<const T*, D> field{};  ///< field[a][cell]; may be null (then only `value`)
  LBDEM_LBM_INLINE void force(index_t cell, T (&F)[D]) const {
    for (int a = 0; a < D; ++a) {
      const auto s = static_cast<std::size_t>(a);
      F[a] = value[s] + (field[s] ? field[s][cell] : T(0));
    }
  }
};

/// A forcing scheme for real type T in D dimensions.
template <class F, class T, int D>
concept ForcingScheme = requires(const F& f, index_t cell, T (&out)[D]) {
  { F::active } -> std::convertible_to<bool>;
  f.force(cell, out);
};

}  // namespace lbdem::lbm
