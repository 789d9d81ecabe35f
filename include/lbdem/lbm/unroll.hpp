#pragma once
// Compile-time loop unrolling: unroll<N>(f) calls f(std::integral_constant<int, i>) for i < N.
// Kernels index the lattice's constexpr tables with these constants, so multiplications by the
// velocity components 0 and +-1 fold away and the per-cell arrays become registers.
#include <type_traits>
#include <utility>

/// Forces inlining of the per-cell functions into the sweep: the inner x loop only vectorizes
/// when the whole cell update is visible in it (g++ 12 does not inline it on its own).
#if defined(__GNUC__) || defined(__clang__)
#define LBDEM_LBM_INLINE inline __attribute__((always_inline))
#else
#define LBDEM_LBM_INLINE inline
#endif

/// Keeps a per-stretch loop out of line and inlines everything it calls: the sweep's loops over
/// cells, so that each sees the whole cell update whatever else the sweep inlines (g++'s budget).
#if defined(__GNUC__) || defined(__clang__)
#define LBDEM_LBM_FLATTEN __attribute__((noinline, flatten))
#else
#define LBDEM_LBM_FLATTEN
#endif

namespace lbdem::lbm::detail {

template <class F, int... I>
LBDEM_LBM_INLINE void unroll_impl(F& f, std::integer_sequence<int, I...> /*unused*/) {
  (f(std::integral_constant<int, I>{}), ...);
}

template <int N, class F>
LBDEM_LBM_INLINE void unroll(F&& f) {
  unroll_impl(f, std::make_integer_sequence<int, N>{});
}

}  // namespace lbdem::lbm::detail
