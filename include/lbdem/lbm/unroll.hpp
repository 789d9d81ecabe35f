#pragma once
// Compile-time loop unrolling: unroll<N>(f) calls f(std::integral_constant<int, i>) for i < N.
// Kernels index the lattice's constexpr tables with these constants, so multiplications by the
// velocity components 0 and +-1 fold away and the per-cell arrays become registers.
#include <type_traits>
#include <utility>

namespace lbdem::lbm::detail {

template <int N, class F>
inline void unroll(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) { (f(std::integral_constant<int, I>{}), ...); }
  (std::make_integer_sequence<int, N>{});
}

}  // namespace lbdem::lbm::detail
