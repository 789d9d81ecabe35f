#pragma once
// Packing generation by deposition under gravity: particles start on a jittered lattice above the
// floor (no overlaps, polydisperse radii), fall and settle. Frictionless settling gives a dense
// packing, high friction a loose one; solid_fraction() measures what was reached.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/system.hpp"

namespace lbdem::dem {

template <Real T, int D>
struct LatticeFill {
  Vec<T, D> lo, hi;         ///< region filled with lattice sites
  T radius = T(0.5e-3);     ///< mean radius
  T polydispersity = T(0);  ///< radii uniform in [r (1 − p), r (1 + p)]
  T spacing = T(1.01);      ///< lattice spacing in units of the largest diameter
  T jitter = T(0);          ///< random displacement per axis, fraction of the free gap
  unsigned seed = 1;
  int material = 0;
};

/// Fills the region with one particle per simple-cubic (square) lattice site. Returns the count.
template <class Sys>
index_t fill_lattice(Sys& sys, const LatticeFill<typename Sys::T, Sys::D>& f) {
  using T = typename Sys::T;
  constexpr int D = Sys::D;
  require(f.radius > 0, "fill_lattice: radius = ", f.radius, " must be > 0");
  require(f.polydispersity >= 0 && f.polydispersity < 1,
          "fill_lattice: polydispersity = ", f.polydispersity, " must be in [0, 1)");
  require(f.spacing >= 1, "fill_lattice: spacing = ", f.spacing,
          " (in largest diameters) must be >= 1 so that particles do not overlap");
  require(f.jitter >= 0 && f.jitter <= 1, "fill_lattice: jitter = ", f.jitter,
          " must be in [0, 1]");
  const T rmax = f.radius * (1 + f.polydispersity);
  const T a = 2 * rmax * f.spacing;
  std::array<index_t, D> n;
  index_t total = 1;
  for (int d = 0; d < D; ++d) {
    n[std::size_t(d)] = static_cast<index_t>(std::floor((f.hi[d] - f.lo[d]) / a));
    require(n[std::size_t(d)] >= 1, "fill_lattice: region too small on axis ", d, " for spacing ",
            a);
    total *= n[std::size_t(d)];
  }
  std::mt19937 rng(f.seed);
  std::uniform_real_distribution<T> u(T(-1), T(1));
  const T free_gap = T(0.5) * (a - 2 * rmax);
  for (index_t k = 0; k < total; ++k) {
    Vec<T, D> x;
    index_t c = k;
    for (int d = 0; d < D; ++d) {
      x[d] = f.lo[d] + (T(c % n[std::size_t(d)]) + T(0.5)) * a + f.jitter * free_gap * u(rng);
      c /= n[std::size_t(d)];
    }
    const T r = f.radius * (1 + f.polydispersity * u(rng));
    sys.add_particle(x, Vec<T, D>::Zero(), r, f.material);
  }
  return total;
}

/// Runs until the kinetic energy per particle is below ke_per_particle (or max_steps).
/// Returns the steps taken.
template <class Sys>
long settle(Sys& sys, typename Sys::T dt, typename Sys::T ke_per_particle, long max_steps,
            long check_every = 200) {
  const auto n = std::max<index_t>(1, sys.particles.size());
  long s = 0;
  while (s < max_steps) {
    sys.run(dt, check_every);
    s += check_every;
    if (sys.kinetic_energy() / typename Sys::T(n) < ke_per_particle) break;
  }
  return s;
}

/// Solid fraction in the box [lo, hi]: the fraction of sample points (spacing r_min/res) that lie
/// inside some particle (periodic images included). Accurate to about 1 % for res = 8.
template <class Sys>
double solid_fraction(const Sys& sys, const Vec<typename Sys::T, Sys::D>& lo,
                      const Vec<typename Sys::T, Sys::D>& hi, int res = 8) {
  using T = typename Sys::T;
  constexpr int D = Sys::D;
  const auto& p = sys.particles;
  if (p.size() == 0) return 0;
  const T rmin = *std::min_element(p.radius.begin(), p.radius.end());
  std::array<index_t, D> n;
  std::array<double, D> hs;  // per-axis spacing: n cells fill [lo, hi] exactly
  std::size_t total = 1;
  for (int d = 0; d < D; ++d) {
    const double len = double(hi[d] - lo[d]);
    require(len > 0, "solid_fraction: empty region on axis ", d);
    n[std::size_t(d)] = std::max<index_t>(1, index_t(std::ceil(len * res / double(rmin))));
    hs[std::size_t(d)] = len / double(n[std::size_t(d)]);
    total *= std::size_t(n[std::size_t(d)]);
  }
  require(total < (std::size_t(1) << 31), "solid_fraction: too many sample points; lower res");
  std::vector<char> inside(total, 0);
  const auto& dom = sys.domain();
  for (index_t i = 0; i < p.size(); ++i) {
    const double r = double(p.radius[std::size_t(i)]);
    // periodic images: shifts of −L, 0, +L on periodic axes
    constexpr int nimg = (D == 2) ? 9 : 27;
    for (int im = 0; im < nimg; ++im) {
      std::array<double, D> c;
      bool skip = false;
      int code = im;
      for (int d = 0; d < D; ++d) {
        const int s = code % 3 - 1;
        code /= 3;
        if (s != 0 && !dom.periodic[std::size_t(d)]) {
          skip = true;
          break;
        }
        c[std::size_t(d)] = double(p.x[std::size_t(d)][std::size_t(i)]) + s * double(dom.length(d));
      }
      if (skip) continue;
      std::array<index_t, D> a, b;
      for (int d = 0; d < D; ++d) {
        const double h = hs[std::size_t(d)];
        a[std::size_t(d)] =
            std::max<index_t>(0, index_t(std::ceil((c[std::size_t(d)] - r - lo[d]) / h - 0.5)));
        b[std::size_t(d)] = std::min<index_t>(
            n[std::size_t(d)] - 1, index_t(std::floor((c[std::size_t(d)] + r - lo[d]) / h - 0.5)));
        if (a[std::size_t(d)] > b[std::size_t(d)]) skip = true;
      }
      if (skip) continue;
      std::array<index_t, D> q = a;
      for (;;) {
        double r2 = 0;
        std::size_t flat = 0;
        for (int d = D - 1; d >= 0; --d) {
          const double y =
              lo[d] + (double(q[std::size_t(d)]) + 0.5) * hs[std::size_t(d)] - c[std::size_t(d)];
          r2 += y * y;
          flat = flat * std::size_t(n[std::size_t(d)]) + std::size_t(q[std::size_t(d)]);
        }
        if (r2 <= r * r) inside[flat] = 1;
        int d = 0;
        while (d < D && ++q[std::size_t(d)] > b[std::size_t(d)])
          q[std::size_t(d)] = a[std::size_t(d)], ++d;
        if (d == D) break;
      }
    }
  }
  std::size_t count = 0;
  for (const char v : inside) count += std::size_t(v);
  return double(count) / double(total);
}

}  // namespace lbdem::dem
