#pragma once
// Exact geometry for the box kernel: area of a disk and volume of a sphere inside an axis-aligned
// corner region {x < a, y < b (, z < c)}, from which the part of a particle inside any cell follows
// by inclusion-exclusion over the cell's corners (so the parts add up to the whole particle to
// rounding); and the fraction of a segment inside a cell for contact-stress line integrals.
//
// Both are closed forms: the disk-corner area directly; the sphere by integrating circular
// segments over slices analytically (caps, two-plane volumes, and the octant beyond a corner),
// with atan2 forms that stay accurate at tangency. A slice-quadrature version is kept as an
// independent check (detail::sphere_corner_volume_by_slices; tests/cg/test_geometry.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace lbdem::cg::geom {

/// 8-point Gauss-Legendre on [-1, 1].
inline constexpr std::array<double, 8> gl8_x{
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
inline constexpr std::array<double, 8> gl8_w{
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

/// Sorts a few values in place (insertion sort: the lists here hold at most a few dozen).
inline void sort_small(double* a, int n) {
  for (int i = 1; i < n; ++i) {
    const double v = a[i];
    int j = i - 1;
    for (; j >= 0 && a[j] > v; --j) a[j + 1] = a[j];
    a[j + 1] = v;
  }
}

/// ∫ sqrt(r^2 - y^2) dy from -r to y (y clamped to [-r, r]).
inline double half_chord_integral(double r, double y) {
  y = std::clamp(y, -r, r);
  // (r - y)(r + y), not r² - y²: exactly 0 at y = ±r even when the compiler contracts to FMA.
  const double s = std::sqrt(std::max(0.0, (r - y) * (r + y)));
  // asin(y/r) as atan2(y, s): accurate near y = ±r.
  return 0.5 * (y * s + r * r * (std::atan2(y, s) + 0.5 * std::numbers::pi));
}

/// Area of the disk of radius r centred at the origin inside {y < b, z < c}. Closed form.
inline double disk_corner_area(double r, double b, double c) {
  if (r <= 0 || b <= -r || c <= -r) return 0;
  const double bb = std::min(b, r);
  const double chord = half_chord_integral(r, bb);  // ∫ h dy over [-r, bb], h = half chord
  if (c >= r) return 2 * chord;
  // Over [-r, bb] the z-extent below c is h + clamp(c, -h, h): h + c where |y| < yc, else 2h
  // (c > 0) or 0 (c < 0).
  const double yc = std::sqrt((r - c) * (r + c));
  const double inner = std::max(0.0, std::min(bb, yc) + yc);
  double outer = half_chord_integral(r, std::min(bb, -yc));
  if (bb > yc) outer += chord - half_chord_integral(r, yc);
  const double sgn = c > 0 ? 1.0 : (c < 0 ? -1.0 : 0.0);
  return chord + c * inner + sgn * outer;
}

namespace detail {
/// Φ_s(z) = ∫ A dz of the circular segment A = ρ² acos(-s/ρ) + s sqrt(ρ² - s²) (the part of
/// the disk of radius ρ, ρ² = 1 - z², below the chord at s), for |z| <= k = sqrt(1 - s²); by
/// parts:
///   (z - z³/3) acos(-s/ρ) + s (k² + 2)/3 asin(z/k) + (2/3) s z sqrt(k² - z²)
///   - (2/3) atan(s z / sqrt(k² - z²)),
/// with S = sqrt(k² - z²) = sqrt(ρ² - s²) from (k - z)(k + z): acos(-s/ρ) = atan2(S, -s) and
/// asin(z/k) = atan2(z, S) stay accurate at the tangency z = ±k, where acos/asin lose half the
/// digits.
inline double segment_antiderivative(double s, double k, double z) {
  z = std::clamp(z, -k, k);
  const double S = std::sqrt(std::max(0.0, (k - z) * (k + z)));
  const double ac = s == 0 ? 0.5 * std::numbers::pi : std::atan2(S, -s);  // atan2(0, -0) = π
  return (z - z * z * z / 3) * ac + s * (k * k + 2) / 3 * std::atan2(z, S) + 2.0 / 3.0 * s * z * S -
         2.0 / 3.0 * std::atan2(s * z, S);
}
inline double unit_cap(double s) {  // volume of the unit sphere in {x > s}
  const double h = 1 - std::clamp(s, -1.0, 1.0);
  return std::numbers::pi * h * h * (3 - h) / 3;
}
}  // namespace detail

/// Volume of the unit sphere inside {y < b, z < c} (|b| < 1, c <= 1): closed form. Slices z
/// carry the circular segment A = ρ² acos(-b/ρ) + b sqrt(ρ² - b²), ρ² = 1 - z², for |z| < k =
/// sqrt(1 - b²) (else the whole disk for b > 0, nothing for b < 0); A integrates to
/// detail::segment_antiderivative (checked against 30-digit quadrature in
/// tests/cg/test_geometry.cpp).
inline double unit_sphere_two_plane_volume(double b, double c) {
  const double pi = std::numbers::pi;
  if (b >= 1) return pi * (c - c * c * c / 3 + 2.0 / 3);  // cap below z = c
  if (b <= -1 || c <= -1) return 0;
  const double k = std::sqrt((1 - b) * (1 + b));
  const auto phi = [&](double z) { return detail::segment_antiderivative(b, k, z); };
  const auto disk = [&](double z0, double z1) {  // ∫ π (1 - z²) over [z0, z1] if b > 0
    if (b <= 0 || z1 <= z0) return 0.0;
    return pi * ((z1 - z1 * z1 * z1 / 3) - (z0 - z0 * z0 * z0 / 3));
  };
  c = std::min(c, 1.0);
  double v = disk(-1, std::min(c, -k));
  if (c > -k) v += phi(c) - phi(-k);
  if (c > k) v += disk(k, c);
  return v;
}

/// Volume of the unit sphere inside {x > a, y > b, z > c} for a, b, c >= 0: closed form.
/// Slices x carry the disk corner beyond (b, c),
///   Q = ½ρ²(3π/2 - acos(-c/ρ) - acos(-b/ρ)) - ½ c sqrt(ρ² - c²) - ½ b sqrt(ρ² - b²) + b c,
/// for x < sqrt(1 - b² - c²); with Φ_s = ∫ [ρ² acos(-s/ρ) + s sqrt(ρ² - s²)] the square roots
/// cancel: ∫ Q = ¾π (x - x³/3) - ½ (Φ_b + Φ_c) + b c x.
inline double unit_sphere_octant_volume(double a, double b, double c) {
  const double e = 1 - b * b - c * c;
  if (a * a >= e) return 0;
  const double xm = std::sqrt(e), kb = std::sqrt((1 - b) * (1 + b)),
               kc = std::sqrt((1 - c) * (1 + c));
  const auto F = [&](double x) {
    return 0.75 * std::numbers::pi * (x - x * x * x / 3) -
           0.5 * (detail::segment_antiderivative(b, kb, x) +
                  detail::segment_antiderivative(c, kc, x)) +
           b * c * x;
  };
  return std::max(0.0, F(xm) - F(a));
}

/// Volume of the unit sphere inside {x < a, y < b, z < c}, |a|, |b|, |c| < 1: closed form, by
/// reflecting negative limits ({x < a} = {y < b, z < c} minus {x > a}) and inclusion-exclusion
/// of caps, two-plane volumes and the octant beyond (a, b, c) for non-negative limits.
inline double unit_sphere_corner_volume(double a, double b, double c) {
  if (a < 0) return unit_sphere_two_plane_volume(b, c) - unit_sphere_corner_volume(-a, b, c);
  if (b < 0) return unit_sphere_two_plane_volume(a, c) - unit_sphere_corner_volume(a, -b, c);
  if (c < 0) return unit_sphere_two_plane_volume(a, b) - unit_sphere_corner_volume(a, b, -c);
  const auto e = [](double s, double t) { return unit_sphere_two_plane_volume(-s, -t); };
  return 4.0 / 3.0 * std::numbers::pi - detail::unit_cap(a) - detail::unit_cap(b) -
         detail::unit_cap(c) + e(a, b) + e(a, c) + e(b, c) - unit_sphere_octant_volume(a, b, c);
}

/// Volume of the sphere of radius r centred at the origin inside {x < a, y < b, z < c}: closed
/// forms for every number of cutting planes.
inline double sphere_corner_volume(double r, double a, double b, double c) {
  if (r <= 0 || a <= -r || b <= -r || c <= -r) return 0;
  a = std::min(a, r);
  b = std::min(b, r);
  c = std::min(c, r);
  const int cut = (a < r) + (b < r) + (c < r);
  const double pi = std::numbers::pi, r3 = r * r * r;
  if (cut == 0) return 4.0 / 3.0 * pi * r3;
  if (cut == 1) {  // a spherical cap of height hc
    const double hc = r + std::min({a, b, c});
    return pi * hc * hc * (3 * r - hc) / 3;
  }
  if (cut == 2) {
    if (a < b) std::swap(a, b);  // a is the uncut limit
    if (a < c) std::swap(a, c);
    return r3 * unit_sphere_two_plane_volume(b / r, c / r);
  }
  return r3 * unit_sphere_corner_volume(a / r, b / r, c / r);
}

namespace detail {
/// The same volume by integrating the disk-corner area over slices (adaptive Gauss-Legendre,
/// ~1e-12 r³): an independent check of the closed forms, used by the tests.
inline double sphere_corner_volume_by_slices(double r, double a, double b, double c) {
  if (r <= 0 || a <= -r || b <= -r || c <= -r) return 0;
  a = std::min(a, r);
  b = std::min(b, r);
  c = std::min(c, r);
  const double pi = std::numbers::pi;
  // Integrate slices along the axis with the largest limit (b, c are the slice's corner) so that
  // a cut along that axis is rarely needed.
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  // Slices x = r sin θ (so the slice radius r cos θ is analytic in θ), split at the breakpoints:
  // where the slice circle touches the line y = b or z = c (the area then has a (θ - θ0)^(3/2)
  // term: that end of the piece is graded by a square map) or passes through the corner (b, c)
  // (a kink only).
  struct Break {
    double t;
    bool tangent;
  };
  std::array<Break, 8> br{};
  int nb = 0;
  const double half_pi = 0.5 * pi;
  br[nb++] = {-half_pi, false};
  const double top = a >= r ? half_pi : std::asin(a / r);
  const std::array<double, 3> radii2{b * b, c * c, b * b + c * c};
  for (int m = 0; m < 3; ++m) {
    if (radii2[m] < r * r) {
      const double t0 = std::acos(std::sqrt(radii2[m]) / r);  // slice radius at θ = ±t0
      for (double t : {-t0, t0})
        if (t > -half_pi && t < top) br[nb++] = {t, m < 2};
    }
  }
  br[nb++] = {top, false};
  for (int i = 1; i < nb; ++i)  // insertion sort by θ
    for (int j = i; j > 0 && br[j - 1].t > br[j].t; --j) std::swap(br[j - 1], br[j]);

  // 8-point rule on [t0, t0 + dt]; a tangent end is graded (u -> u², or smoothstep for both).
  const auto rule = [&](double t0, double dt, bool left, bool right) {
    double sum = 0;
    for (int q = 0; q < 8; ++q) {
      const double u = 0.5 * (gl8_x[q] + 1);
      double s = u, ds = 1;
      if (left && right) {
        s = u * u * (3 - 2 * u);
        ds = 6 * u * (1 - u);
      } else if (left) {
        s = u * u;
        ds = 2 * u;
      } else if (right) {
        s = 1 - (1 - u) * (1 - u);
        ds = 2 * (1 - u);
      }
      const double rho = r * std::cos(t0 + dt * s);
      sum += gl8_w[q] * ds * rho * disk_corner_area(rho, b, c);
    }
    return 0.5 * dt * sum;  // dx = r cos θ dθ = ρ dθ
  };
  // Adaptive bisection: branch points of the area formula just outside a piece slow the rule
  // down there; bisect until halves and whole agree to 1e-12 r³.
  const double tol = 1e-12 * r * r * r;
  double vol = 0;
  for (int k = 0; k + 1 < nb; ++k) {
    if (br[k + 1].t <= br[k].t) continue;
    struct Piece {
      double t0, dt, est;
      bool left, right;
    };
    std::array<Piece, 48> stack{};
    int sp = 0;
    const double len = br[k + 1].t - br[k].t;
    stack[sp++] = {br[k].t, len, rule(br[k].t, len, br[k].tangent, br[k + 1].tangent),
                   br[k].tangent, br[k + 1].tangent};
    while (sp > 0) {
      const Piece p = stack[--sp];
      const double h = 0.5 * p.dt;
      const double l = rule(p.t0, h, p.left, false), rr = rule(p.t0 + h, h, false, p.right);
      if (std::abs(l + rr - p.est) <= tol || h < 1e-8 || sp + 2 > 48) {
        vol += l + rr;
      } else {
        stack[sp++] = {p.t0, h, l, p.left, false};
        stack[sp++] = {p.t0 + h, h, rr, false, p.right};
      }
    }
  }
  return vol;
}

}  // namespace detail

/// Corner measure in D dimensions (disk area in 2D, sphere volume in 3D).
template <int D>
inline double corner_measure(double r, const std::array<double, D>& u) {
  if constexpr (D == 2)
    return disk_corner_area(r, u[0], u[1]);
  else
    return sphere_corner_volume(r, u[0], u[1], u[2]);
}

/// Disk area (D = 2) or sphere volume (D = 3).
template <int D>
constexpr double ball_measure(double r) {
  if constexpr (D == 2)
    return std::numbers::pi * r * r;
  else
    return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

}  // namespace lbdem::cg::geom
