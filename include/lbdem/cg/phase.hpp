#pragma once
// Jamming / yielding thresholds of the G rheology. classify() (fields.hpp) gives the state from
// G_Y and G_0; estimate_g_yield() estimates G_Y from data as the G where φ first departs from its
// initial value: samples are binned in log G, and G_Y is the lower edge of the first bin (rising
// from the smallest G) whose mean φ differs from φ_initial by more than `tolerance`.
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::cg {

struct YieldEstimate {
  double G_Y = 0;
  bool found = false;  ///< false: φ never left its initial value (G_Y = largest G seen)
};

inline YieldEstimate estimate_g_yield(std::span<const double> G, std::span<const double> phi,
                                      double phi_initial, double tolerance,
                                      int bins_per_decade = 10, index_t min_per_bin = 3) {
  require(G.size() == phi.size(), "cg::estimate_g_yield: ", G.size(), " G values but ", phi.size(),
          " phi values");
  require(tolerance > 0, "cg::estimate_g_yield: tolerance ", tolerance, " must be > 0");
  require(bins_per_decade >= 1 && bins_per_decade <= 100, "cg::estimate_g_yield: ", bins_per_decade,
          " bins per decade, allowed 1 .. 100");
  double lo = INFINITY, hi = 0;
  for (double g : G)
    if (g > 0 && std::isfinite(g)) lo = std::min(lo, g), hi = std::max(hi, g);
  require(hi > 0, "cg::estimate_g_yield: no sample has G > 0");
  const double l0 = std::floor(std::log10(lo) * bins_per_decade);
  const auto nb = static_cast<index_t>(std::floor(std::log10(hi) * bins_per_decade) - l0) + 1;
  std::vector<double> sum(static_cast<std::size_t>(nb), 0.0);
  std::vector<index_t> cnt(static_cast<std::size_t>(nb), 0);
  for (std::size_t i = 0; i < G.size(); ++i) {
    if (!(G[i] > 0) || !std::isfinite(G[i])) continue;
    const auto b = static_cast<index_t>(std::floor(std::log10(G[i]) * bins_per_decade) - l0);
    sum[static_cast<std::size_t>(b)] += phi[i];
    cnt[static_cast<std::size_t>(b)] += 1;
  }
  for (index_t b = 0; b < nb; ++b) {
    if (cnt[b] < min_per_bin) continue;
    if (std::abs(sum[b] / cnt[b] - phi_initial) > tolerance)
      return {std::pow(10.0, (l0 + b) / bins_per_decade), true};
  }
  return {hi, false};
}

}  // namespace lbdem::cg
