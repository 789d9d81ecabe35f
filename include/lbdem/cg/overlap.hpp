#pragma once
// Exact geometry for the box kernel: area of a disk and volume of a sphere inside an axis-aligned
// corner region {x < a, y < b (, z < c)}, from which the part of a particle inside any cell follows
// by inclusion-exclusion over the cell's corners (so the parts add up to the whole particle to
// rounding); and the fraction of a segment inside a cell for contact-stress line integrals.
//
// The disk-corner area is closed form. The sphere-corner volume integrates that area over slices
// x = R sin θ (the slice radius R cos θ is then analytic in θ): the integrand is analytic between
// the breakpoints where the slice radius meets |b|, |c| or sqrt(b^2 + c^2); each piece is mapped by
// u -> 3u^2 - 2u^3 (which turns the (θ - θ0)^(3/2) edge behaviour into an analytic one) and
// integrated by 8-point Gauss-Legendre with adaptive bisection (accuracy ~1e-14 R^3: see
// tests/cg/test_geometry.cpp).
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

/// Volume of the unit sphere inside {y < b, z < c} (|b| < 1, c <= 1): closed form. Slices z
/// carry the circular segment A = ρ² acos(-b/ρ) + b sqrt(ρ² - b²), ρ² = 1 - z², for |z| < k =
/// sqrt(1 - b²) (else the whole disk for b > 0, nothing for b < 0); its antiderivative (by parts)
///   Φ(z) = (z - z³/3) acos(-b/ρ) + b (k² + 2)/3 asin(z/k) + (2/3) b z sqrt(k² - z²)
///          - (2/3) atan(b z / sqrt(k² - z²))
/// (checked against 30-digit quadrature in tests/cg/test_geometry.cpp).
inline double unit_sphere_two_plane_volume(double b, double c) {
  const double pi = std::numbers::pi;
  const double k = std::sqrt((1 - b) * (1 + b));
  const auto phi = [&](double z) {
    z = std::clamp(z, -k, k);
    // s = sqrt(ρ² - b²) from (k - z)(k + z): acos(-b/ρ) = atan2(s, -b) and asin(z/k) =
    // atan2(z, s) stay accurate at the tangency z = ±k, where acos/asin lose half the digits.
    const double s = std::sqrt(std::max(0.0, (k - z) * (k + z)));
    const double ac = b == 0 ? 0.5 * pi : std::atan2(s, -b);  // atan2(0, -0) would give π
    return (z - z * z * z / 3) * ac + b * (k * k + 2) / 3 * std::atan2(z, s) +
           2.0 / 3.0 * b * z * s - 2.0 / 3.0 * std::atan2(b * z, s);
  };
  const auto disk = [&](double z0, double z1) {  // ∫ π (1 - z²) over [z0, z1] if b > 0
    if (b <= 0 || z1 <= z0) return 0.0;
    return pi * ((z1 - z1 * z1 * z1 / 3) - (z0 - z0 * z0 * z0 / 3));
  };
  double v = disk(-1, std::min(c, -k));
  if (c > -k) v += phi(c) - phi(-k);
  if (c > k) v += disk(k, c);
  return v;
}

/// Volume of the sphere of radius r centred at the origin inside {x < a, y < b, z < c}.
inline double sphere_corner_volume(double r, double a, double b, double c) {
  if (r <= 0 || a <= -r || b <= -r || c <= -r) return 0;
  a = std::min(a, r);
  b = std::min(b, r);
  c = std::min(c, r);
  const int cut = (a < r) + (b < r) + (c < r);
  const double pi = std::numbers::pi;
  if (cut == 0) return 4.0 / 3.0 * pi * r * r * r;
  if (cut == 1) {  // a spherical cap of height hc
    const double hc = r + std::min({a, b, c});
    return pi * hc * hc * (3 * r - hc) / 3;
  }
  // Integrate slices along the axis with the largest limit (b, c are the slice's corner) so that
  // a cut along that axis is rarely needed.
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (cut == 2) return r * r * r * unit_sphere_two_plane_volume(b / r, c / r);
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
