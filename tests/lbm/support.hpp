#pragma once
// Helpers shared by the lbm tests: run to a steady state, error norms, observed order.
#include <cmath>
#include <functional>
#include <vector>

namespace lbdem_test {

/// Steps `fluid` in chunks until probe() changes by less than tol (relative) between chunks or
/// max_steps is reached; returns the steps taken.
template <class Fluid, class Probe>
long long run_to_steady(Fluid& fluid, Probe probe, double tol, long long max_steps,
                        long long chunk = 200) {
  double last = probe();
  while (fluid.steps() < max_steps) {
    fluid.run(chunk);
    const double now = probe();
    if (std::abs(now - last) <= tol * std::abs(now)) break;
    last = now;
  }
  return fluid.steps();
}

/// Relative L2 error sqrt(sum (a-b)^2 / sum b^2).
inline double rel_l2(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0, n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    e += (a[k] - b[k]) * (a[k] - b[k]);
    n += b[k] * b[k];
  }
  return std::sqrt(e / n);
}

/// Least-squares slope of log(err) against log(1/h) for resolutions n (h = 1/n).
inline double observed_order(const std::vector<double>& n, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(n.size());
  for (std::size_t k = 0; k < n.size(); ++k) {
    const double x = std::log(n[k]);
    const double y = std::log(err[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return -(m * sxy - sx * sy) / (m * sxx - sx * sx);
}

}  // namespace lbdem_test
