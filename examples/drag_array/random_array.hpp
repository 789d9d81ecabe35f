#pragma once
// A random array of N equal spheres in a periodic cube, for the drag of random packings (van der
// Hoef, Beetstra & Kuipers 2005, J. Fluid Mech. 528:233): centres uniform at random, then the
// overlaps pushed apart (each overlapping pair moved apart along its line of centres by half
// the overlap each, all pairs at once) while the spheres grow from half their size to full size
// over the first iterations, until no two spheres are closer than 2a (1 + gap). This
// force-biased relaxation reaches φ = 0.6 with a few hundred spheres in well under a second;
// near random close packing (φ ≈ 0.64) it stops converging and the driver says so.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem::examples::drag_array {

struct RandomArray {
  std::vector<std::array<double, 3>> centres;
  long iterations = 0;
  double smallest_gap = 0;  ///< the smallest (centre distance − 2a) / 2a reached
};

/// n spheres of radius a in the periodic cube [0, L)³ (any unit), separated by at least
/// 2a (1 + gap).
inline RandomArray random_array(int n, double L, double a, unsigned seed, double gap = 0.01,
                                long max_iterations = 200000) {
  require(n >= 1 && L > 0 && a > 0, "random_array: n = ", n, ", L = ", L, ", a = ", a,
          " must be positive");
  const double phi = n * 4.0 / 3.0 * 3.14159265358979323846 * a * a * a / (L * L * L);
  require(phi < 0.64, "random_array: phi = ", phi, " is at or beyond random close packing (0.64)");
  RandomArray out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, L);
  auto& x = out.centres;
  x.resize(std::size_t(n));
  for (auto& c : x) c = {u(rng), u(rng), u(rng)};
  const long grow = 2000;  // iterations over which the spheres grow to full size
  std::vector<std::array<double, 3>> push(x.size());
  for (long it = 0; it < max_iterations; ++it) {
    const double scale = it < grow ? 0.5 + 0.5 * double(it) / double(grow) : 1.0;
    const double d = 2 * a * (1 + gap) * scale;
    for (auto& p : push) p = {0, 0, 0};
    double worst = 1;  // smallest centre distance / d
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j) {
        std::array<double, 3> dx;
        double r2 = 0;
        for (std::size_t k = 0; k < 3; ++k) {
          dx[k] = x[i][k] - x[j][k];
          dx[k] -= L * std::nearbyint(dx[k] / L);
          r2 += dx[k] * dx[k];
        }
        if (r2 >= d * d) continue;
        const double r = std::sqrt(r2);
        worst = std::min(worst, r / d);
        const double s = r > 0 ? 0.5 * (d - r) / r : 0.5 * d;  // coincident: apart along x
        if (r == 0) dx = {1, 0, 0};
        for (std::size_t k = 0; k < 3; ++k) push[i][k] += s * dx[k], push[j][k] -= s * dx[k];
      }
    out.iterations = it + 1;
    if (it >= grow && worst >= 1) break;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t k = 0; k < 3; ++k) {
        x[i][k] += push[i][k];
        x[i][k] -= L * std::floor(x[i][k] / L);
      }
  }
  double closest = 4 * L * L;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      double r2 = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        double dk = x[i][k] - x[j][k];
        dk -= L * std::nearbyint(dk / L);
        r2 += dk * dk;
      }
      closest = std::min(closest, r2);
    }
  out.smallest_gap = x.size() > 1 ? std::sqrt(closest) / (2 * a) - 1 : 1;
  require(out.smallest_gap >= 0, "random_array: ", n, " spheres at phi = ", phi,
          " still overlap after ", out.iterations, " iterations (smallest gap ", out.smallest_gap,
          " of a diameter); use a lower phi");
  return out;
}

}  // namespace lbdem::examples::drag_array
