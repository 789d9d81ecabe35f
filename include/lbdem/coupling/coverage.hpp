#pragma once
// Solid coverage of a lattice cell by a sphere (3D) or disk (2D): the fraction ε ∈ [0, 1] of the
// cell that the particle covers. Lattice units throughout: cells are unit cubes centred on
// integer coordinates, so cell i spans [i − ½, i + ½] on each axis.
//
// Three estimators, each a policy (concept CoverageEstimator):
//   DistanceRamp      ε from the distance of the cell centre to the surface, a one-cell linear
//                     ramp whose width is corrected so the integral of ε equals the particle
//                     volume exactly. Continuous in the particle position (smooth forces), one
//                     sqrt per cell: the default.
//   SubcellSampling<N> counts the N^D sub-cell centres inside the particle; converges as N⁻², but
//                     ε jumps by N^−D as the particle moves.
//   EdgeLength        the paper's code (MechSys): the fraction of the cell's edges (12 in 3D,
//                     4 in 2D) that lies inside the particle. Continuous, biased for small
//                     particles; use it to reproduce the paper's runs.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::coupling {

/// An estimator turns a particle radius into per-particle parameters once (prepare), gives the
/// largest centre-to-cell-centre distance per axis at which ε can be non-zero (reach), and
/// evaluates ε for a cell centre at `rel` from the particle centre (coverage).
template <class E, class T, int D>
concept CoverageEstimator = requires(const E& e, T radius, const Vec<T, D>& rel,
                                     const typename E::template Shape<T>& s) {
  { e.template prepare<T, D>(radius) } -> std::same_as<typename E::template Shape<T>>;
  { e.template reach<T, D>(s) } -> std::convertible_to<T>;
  { e.template coverage<T, D>(s, rel) } -> std::convertible_to<T>;
};

/// Distance ramp with a volume-exact width. ε = clamp(a − |rel|, 0, 1) where a is chosen so that
/// ∫ε dV = V_p: for a ≥ 1 the ramp is centred on an effective radius r_e = a − ½ with
/// (3D) (4/3)r_e³ + r_e/3 = (4/3)r³, (2D) r_e² + 1/12 = r²; for small particles (a < 1)
/// (3D) πa⁴/3 = V_p, (2D) πa³/3 = V_p. The lattice sum of a one-cell ramp matches its integral
/// closely because a unit-width ramp filters the lattice's aliasing frequencies.
struct DistanceRamp {
  template <Real T>
  struct Shape {
    T a;  // the distance at which ε reaches 0
  };

  template <Real T, int D>
  [[nodiscard]] Shape<T> prepare(T radius) const {
    static_assert(D == 2 || D == 3,
                  "DistanceRamp: coverage is defined for disks (2D) and spheres (3D)");
    if constexpr (D == 3) {
      const T r3 = radius * radius * radius;
      if (r3 < T(0.25)) return {std::pow(T(4) * r3, T(0.25))};
      // Newton on g(r_e) = 4 r_e³ + r_e − 4 r³, monotone increasing; start at r_e = r.
      T re = radius;
      for (int it = 0; it < 30; ++it) {
        const T g = T(4) * re * re * re + re - T(4) * r3;
        const T step = g / (T(12) * re * re + T(1));
        re -= step;
        if (std::abs(step) <= T(8) * std::numeric_limits<T>::epsilon() * re) break;
      }
      return {re + T(0.5)};
    } else {
      const T r2 = radius * radius;
      if (r2 < T(1) / T(3)) return {std::cbrt(T(3) * r2)};
      return {std::sqrt(r2 - T(1) / T(12)) + T(0.5)};
    }
  }
  template <Real T, int D>
  [[nodiscard]] T reach(const Shape<T>& s) const {
    return s.a;
  }
  template <Real T, int D>
  [[nodiscard]] T coverage(const Shape<T>& s, const Vec<T, D>& rel) const {
    return std::clamp(s.a - rel.norm(), T(0), T(1));
  }
};

/// Fraction of the cell below the particle's tangent plane: the cell's exact volume fraction
/// under the half-space n·y ≤ d, n the outward normal at the nearest surface point and d the
/// signed distance of the cell centre inside an effective radius r_e (Scardovelli & Zaleski 2000,
/// J. Comput. Phys. 164:228, the inclusion–exclusion formula over the cube's vertices). This is the
/// half-space indicator filtered by the cell itself, so the lattice sum of ε has almost no
/// aliasing error; the mean curvature error is removed through r_e, which is set (as for the ramp,
/// since the projected cell has variance 1/12 along any normal) by (4/3)r_e³ + r_e/3 = (4/3)r³ in
/// 3D and r_e² + 1/12 = r² in 2D. Particles under one cell across use DistanceRamp's small-particle
/// form. Continuous in the particle position: the accurate choice for forces and volume.
struct PlaneCut {
  template <Real T>
  struct Shape {
    T re;        // effective radius of the tangent plane
    T reach;     // beyond this centre distance ε = 0
    T inner;     // below this centre distance ε = 1
    bool small;  // particle smaller than a cell: use the ramp
    T ramp_a;
  };

  template <Real T, int D>
  [[nodiscard]] Shape<T> prepare(T radius) const {
    const auto ramp = DistanceRamp{}.prepare<T, D>(radius);
    const T half_diag = T(0.5) * std::sqrt(T(D));
    if (radius < T(1)) return {T(0), ramp.a, T(0), true, ramp.a};
    T re = ramp.a - T(0.5);  // the ramp solves the same width equation for a ≥ 1
    return {re, re + half_diag, std::max(T(0), re - half_diag), false, ramp.a};
  }
  template <Real T, int D>
  [[nodiscard]] T reach(const Shape<T>& s) const {
    return s.reach;
  }
  template <Real T, int D>
  [[nodiscard]] T coverage(const Shape<T>& s, const Vec<T, D>& rel) const {
    const T dist = rel.norm();
    if (s.small) return std::clamp(s.ramp_a - dist, T(0), T(1));
    if (dist >= s.reach) return T(0);
    if (dist <= s.inner) return T(1);
    // Cancellation in the vertex formula grows as 1/min(m): evaluate in double.
    double m[3] = {0, 0, 0};
    double msum = 0;
    for (int i = 0; i < D; ++i) {
      m[i] = std::abs(double(rel[i]) / double(dist));
      msum += m[i];
    }
    const double alpha = (double(s.re) - double(dist)) + 0.5 * msum;  // plane m·x = α in [0,1]^D
    return T(unit_cube_fraction<D>(m, alpha));
  }

  /// ε of the n cells rel + (j, 0[, 0]), j < n, in one vector loop: coverage() without its
  /// branches (the early outs become selects, the sort a min/max network, the vertex sum the
  /// unrolled full_rank_fraction). Cells whose normal has a component below full_rank_fraction's
  /// limit, rare, are redone by coverage(); so are small particles. The same ε to round-off
  /// (multiply-adds contract differently in the vector loop).
#if defined(__clang__)  // clang may report the simd loop below as a failed request
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
  template <Real T, int D>
  void coverage_row(const Shape<T>& s, const Vec<T, D>& rel, index_t n, T* redo, T* eps) const {
    const auto scalar = [&](index_t j) {
      Vec<T, D> r = rel;
      r[0] += T(j);
      return coverage<T, D>(s, r);
    };
    if (s.small) {
      for (index_t j = 0; j < n; ++j) eps[j] = scalar(j);
      return;
    }
    double perp2 = 0;
    for (int a = 1; a < D; ++a) perp2 += double(rel[a]) * double(rel[a]);
    const double a1 = std::abs(double(rel[1])), a2 = D == 3 ? std::abs(double(rel[D - 1])) : 0.0;
    const double re = double(s.re), reach = double(s.reach), inner = double(s.inner);
    const double x0 = double(rel[0]);
#pragma omp simd
    for (index_t j = 0; j < n; ++j) {
      const double x = x0 + double(j);
      const double dist = std::sqrt(x * x + perp2);
      const double inv = 1.0 / std::max(dist, 1e-300);
      const double m0 = std::abs(x) * inv, m1 = a1 * inv, m2 = a2 * inv;
      const double msum = m0 + m1 + (D == 3 ? m2 : 0.0);
      const double alpha = (re - dist) + 0.5 * msum;
      double lo, mid, hi;  // ascending
      if constexpr (D == 2) {
        lo = std::min(m0, m1), mid = std::max(m0, m1), hi = 0;
      } else {
        const double a = std::min(m0, m1), b = std::max(m0, m1);
        lo = std::min(a, m2);
        const double c = std::max(a, m2);
        mid = std::min(b, c), hi = std::max(b, c);
      }
      const double ms[3] = {lo, mid, hi};
      const double cut = full_rank_fraction<D>(ms, alpha);
      const double e = dist >= reach ? 0.0 : dist <= inner ? 1.0 : cut;
      eps[j] = T(e);
      redo[j] = (lo < 1e-4 && dist < reach && dist > inner) ? T(1) : T(0);
    }
    for (index_t j = 0; j < n; ++j)
      if (redo[j] != T(0)) eps[j] = scalar(j);
  }
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

  /// Volume of {x ∈ [0,1]^D : m·x ≤ α} for m_i ≥ 0, |m|₂ = 1.
  template <int D>
  static double unit_cube_fraction(double m[3], double alpha) {
    std::sort(m, m + D);  // ascending: drop the near-zero components from the front
    const double tiny = 1e-4;
    if (m[0] >= tiny) return full_rank_fraction<D>(m, alpha);
    int first = 0;
    while (first < D - 1 && m[first] < tiny) ++first;
    const int dim = D - first;
    const double* mm = m + first;
    double total = 0;
    for (int v = 0; v < (1 << dim); ++v) {
      double mv = 0;
      int bits = 0;
      for (int i = 0; i < dim; ++i) {
        if (v & (1 << i)) {
          mv += mm[i];
          ++bits;
        }
      }
      const double t = std::max(0.0, alpha - mv);
      const double p = dim == 1 ? t : dim == 2 ? t * t : t * t * t;
      total += (bits % 2 ? -p : p);
    }
    double denom = 1;
    for (int i = 0; i < dim; ++i) denom *= mm[i] * double(i + 1);  // dim! · Π m_i
    return std::clamp(total / denom, 0.0, 1.0);
  }

  /// unit_cube_fraction() with no component dropped, unrolled over the 2^D vertices in the same
  /// order, without the loops' branches. Equal to rounding only, since g++ contracts the unrolled
  /// sum into multiply-adds (up to 9e-12 where the formula cancels).
  template <int D>
  static double full_rank_fraction(const double* m, double alpha) {
    const auto cube = [](double t) { return t * t * t; };
    const auto pos = [](double x) { return std::max(0.0, x); };
    if constexpr (D == 2) {
      const auto square = [](double t) { return t * t; };
      const double total = square(pos(alpha)) - square(pos(alpha - m[0])) -
                           square(pos(alpha - m[1])) + square(pos(alpha - (m[0] + m[1])));
      return std::clamp(total / (m[0] * (m[1] * 2.0)), 0.0, 1.0);
    } else {
      const double m01 = m[0] + m[1];
      const double total = cube(pos(alpha)) - cube(pos(alpha - m[0])) - cube(pos(alpha - m[1])) +
                           cube(pos(alpha - m01)) - cube(pos(alpha - m[2])) +
                           cube(pos(alpha - (m[0] + m[2]))) + cube(pos(alpha - (m[1] + m[2]))) -
                           cube(pos(alpha - (m01 + m[2])));
      return std::clamp(total / ((m[0] * (m[1] * 2.0)) * (m[2] * 3.0)), 0.0, 1.0);
    }
  }
};

/// The shape of estimators that test points against the sphere itself: r² and the per-axis reach
/// r + ½ of a cell centre whose cell can still touch the particle.
struct SphereShaped {
  template <Real T>
  struct Shape {
    T r2;
    T reach;
    T full2;  ///< below this |rel|² every corner of the cell is inside: ε = 1
    T empty2;  ///< at or above this |rel|² the cell's circumscribed ball misses the particle: ε = 0
  };

  template <Real T, int D>
  [[nodiscard]] Shape<T> prepare(T radius) const {
    const T half_diag = T(0.5) * std::sqrt(T(D));
    const T in = std::max(radius - half_diag, T(0));
    return {radius * radius, radius + T(0.5), in * in, (radius + half_diag) * (radius + half_diag)};
  }
  /// 1 or 0 where the whole cell is inside or outside the particle (the cell lies in the ball of
  /// radius √D/2 about its centre, and the particle is convex), −1 where it must be evaluated.
  template <Real T, int D>
  [[nodiscard]] static T trivial(const Shape<T>& s, const Vec<T, D>& rel) {
    const T d2 = rel.squaredNorm();
    if (d2 < s.full2) return T(1);
    if (d2 >= s.empty2) return T(0);
    return T(-1);
  }
  template <Real T, int D>
  [[nodiscard]] T reach(const Shape<T>& s) const {
    return s.reach;
  }
};

/// N^D sub-cell centres tested against the particle. Exact as N → ∞ (error ~ N⁻² in the volume).
template <int N = 4>
struct SubcellSampling : SphereShaped {
  static_assert(N >= 1 && N <= 64, "SubcellSampling<N>: N sub-cells per axis must be in [1, 64]");
  template <Real T, int D>
  [[nodiscard]] T coverage(const Shape<T>& s, const Vec<T, D>& rel) const {
    if (const T t = trivial<T, D>(s, rel); t >= T(0)) return t;
    int inside = 0;
    const T h = T(1) / T(N);
    const T start = -T(0.5) + T(0.5) * h;
    if constexpr (D == 2) {
      for (int j = 0; j < N; ++j) {
        const T y = rel[1] + start + T(j) * h;
        for (int i = 0; i < N; ++i) {
          const T x = rel[0] + start + T(i) * h;
          inside += (x * x + y * y < s.r2) ? 1 : 0;
        }
      }
      return T(inside) / T(N * N);
    } else {
      for (int k = 0; k < N; ++k) {
        const T z = rel[2] + start + T(k) * h;
        for (int j = 0; j < N; ++j) {
          const T y = rel[1] + start + T(j) * h;
          for (int i = 0; i < N; ++i) {
            const T x = rel[0] + start + T(i) * h;
            inside += (x * x + y * y + z * z < s.r2) ? 1 : 0;
          }
        }
      }
      return T(inside) / T(N * N * N);
    }
  }
};

/// MechSys's coverage: the fraction of the cell's edge length inside the particle
/// (Galindo-Torres 2013; Ge et al. 2024 use it with one particle per cell).
struct EdgeLength : SphereShaped {
  template <Real T, int D>
  [[nodiscard]] T coverage(const Shape<T>& s, const Vec<T, D>& rel) const {
    if (const T t = trivial<T, D>(s, rel); t >= T(0)) return t;
    // An edge runs along axis `a` through the two other coordinates at ±½; its inside length is
    // the chord of the particle through that line clipped to [−½, ½].
    auto chord = [&](T along, T perp2) {
      const T h2 = s.r2 - perp2;
      if (h2 <= T(0)) return T(0);
      const T h = std::sqrt(h2);
      return std::max(T(0), std::min(T(0.5), along + h) - std::max(T(-0.5), along - h));
    };
    T inside = 0;
    if constexpr (D == 2) {
      for (int a = 0; a < 2; ++a) {
        const int b = 1 - a;
        for (T sb : {T(-0.5), T(0.5)}) {
          const T pb = rel[b] + sb;
          inside += chord(-rel[a], pb * pb);
        }
      }
      return inside / T(4);
    } else {
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        for (T sb : {T(-0.5), T(0.5)}) {
          for (T sc : {T(-0.5), T(0.5)}) {
            const T pb = rel[b] + sb, pc = rel[c] + sc;
            inside += chord(-rel[a], pb * pb + pc * pc);
          }
        }
      }
      return inside / T(12);
    }
  }

  /// ε of the n cells of one row, cell j at rel + (j, 0[, 0]), into eps[0..n): what coverage()
  /// gives, to rounding, with about a third of the square roots. Along the row the edges
  /// parallel to x keep their distance from the centre (two or four chords whose half-lengths
  /// are computed once), and the edges across x lie in the planes between cells, each plane
  /// shared by two neighbours. Branch-free (a chord of a line that misses the sphere is 0 with
  /// h = 0), so the per-plane and per-cell loops vectorize; a whole cell inside or outside gets
  /// exactly 1 or 0 from its chords, as from coverage()'s shortcut.
  // clang 14 reports some of these `omp simd` loops (the sqrt of a clamped value) as a failed
  // request: a missed optimization, not an error.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
  template <Real T, int D>
  void coverage_row(const Shape<T>& s, const Vec<T, D>& rel, index_t n, T* planes, T* eps) const {
    const auto clip = [](T along, T h) {
      return std::max(T(0), std::min(T(0.5), along + h) - std::max(T(-0.5), along - h));
    };
    const auto half = [&](T perp2) { return std::sqrt(std::max(s.r2 - perp2, T(0))); };
    const T y = rel[1];
    if constexpr (D == 2) {
      const T hx0 = half((y - T(0.5)) * (y - T(0.5))), hx1 = half((y + T(0.5)) * (y + T(0.5)));
#pragma omp simd
      for (index_t k = 0; k <= n; ++k) {  // plane x = rel[0] + k − ½: the edge along y
        const T px = rel[0] + T(k) - T(0.5);
        planes[k] = clip(-y, half(px * px));
      }
#pragma omp simd
      for (index_t j = 0; j < n; ++j) {
        const T x = rel[0] + T(j);
        eps[j] = (clip(-x, hx0) + clip(-x, hx1) + planes[j] + planes[j + 1]) / T(4);
      }
    } else {
      const T z = rel[2];
      const T ym = y - T(0.5), yp = y + T(0.5), zm = z - T(0.5), zp = z + T(0.5);
      const T hx0 = half(ym * ym + zm * zm), hx1 = half(ym * ym + zp * zp);
      const T hx2 = half(yp * yp + zm * zm), hx3 = half(yp * yp + zp * zp);
#pragma omp simd
      for (index_t k = 0; k <= n;
           ++k) {  // plane x = rel[0] + k − ½: two edges along y, two along z
        const T px = rel[0] + T(k) - T(0.5), px2 = px * px;
        planes[k] = clip(-y, half(px2 + zm * zm)) + clip(-y, half(px2 + zp * zp)) +
                    clip(-z, half(px2 + ym * ym)) + clip(-z, half(px2 + yp * yp));
      }
#pragma omp simd
      for (index_t j = 0; j < n; ++j) {
        const T x = rel[0] + T(j);
        eps[j] = (clip(-x, hx0) + clip(-x, hx1) + clip(-x, hx2) + clip(-x, hx3) + planes[j] +
                  planes[j + 1]) /
                 T(12);
      }
    }
  }
#if defined(__clang__)
#pragma clang diagnostic pop
#endif
};

/// Whether estimator E computes whole rows (EdgeLength::coverage_row).
template <class E, class T, int D>
concept RowCoverage = requires(const E& e, const typename E::template Shape<T>& s,
                               const Vec<T, D>& rel, index_t n, T* buf) {
  e.template coverage_row<T, D>(s, rel, n, buf, buf);
};

}  // namespace lbdem::coupling
