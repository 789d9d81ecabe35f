#pragma once
// A parallel loop that stays serial for small work: the coupling runs several short loops per
// step (mapping, reduction), and on a loaded machine each fork/join of an OpenMP region can cost
// a scheduler time slice, far more than a few thousand cell entries take.
#include "lbdem/core/types.hpp"

namespace lbdem::coupling::detail {

/// Work (entries or cells touched) below which a loop runs on one thread.
inline constexpr index_t parallel_threshold = 32768;

template <class F>
void parallel_for_work(index_t n, index_t work, F&& f) {
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (work >= parallel_threshold)
  for (index_t i = 0; i < n; ++i) f(i);
#else
  (void)work;
  for (index_t i = 0; i < n; ++i) f(i);
#endif
}

}  // namespace lbdem::coupling::detail
