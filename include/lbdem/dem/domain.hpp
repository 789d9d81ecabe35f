#pragma once
// The simulation domain: an axis-aligned box, periodic or bounded per axis. A particle whose
// centre leaves a bounded axis is an error (walls should keep it in); periodic axes wrap.
#include <array>
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::dem {

template <Real T, int D>
struct Domain {
  Vec<T, D> lo = Vec<T, D>::Zero();
  Vec<T, D> hi = Vec<T, D>::Ones();
  std::array<bool, D> periodic{};

  [[nodiscard]] T length(int d) const { return hi[d] - lo[d]; }
  void validate() const {
    for (int d = 0; d < D; ++d)
      require(hi[d] > lo[d] && std::isfinite(lo[d]) && std::isfinite(hi[d]), "domain axis ", d,
              ": [", lo[d], ", ", hi[d], "] must be a finite interval with hi > lo");
  }
  /// Minimum-image component of a separation along axis d.
  [[nodiscard]] T image(T dx, int d) const {
    if (!periodic[std::size_t(d)]) return dx;
    const T L = length(d);
    return dx - L * std::nearbyint(dx / L);
  }
  [[nodiscard]] bool inside(const Vec<T, D>& x) const {
    for (int d = 0; d < D; ++d)
      if (!periodic[std::size_t(d)] && (x[d] < lo[d] || x[d] > hi[d])) return false;
    return true;
  }
};

}  // namespace lbdem::dem
