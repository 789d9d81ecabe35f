#pragma once
// Dimensionless numbers of the G rheology (Ge et al., arXiv 2210.08746 and 2408.13730):
//   I = γ̇ d / sqrt(P/ρ_s), J = γ̇ η_f / P, St = I²/J = ρ_s γ̇ d² / η_f,
//   λ(St) = (1 - e^{-18/St}) / (18 - St (1 - e^{-18/St})), G = 12 (J + λ(St) I²).
// λ runs monotonically from 1/18 (St -> 0) to 1/9 (St -> ∞). The formula as written cancels
// catastrophically for large St; with x = 18/St and E = 1 - e^{-x} = -expm1(-x) it is
//   λ = (1/18) (E/x) / ((x - E)/x²),
// and for x < 1 both ratios are summed as their (alternating, fast) Taylor series, so every St in
// [0, ∞] gives λ to a few ulp.
#include <cmath>
#include <limits>

namespace lbdem::cg {

template <class T>
T lambda_st(T st) {
  if (!(st > 0)) return T(1) / T(18);  // St = 0 (and, defensively, negative/NaN input)
  if (std::isinf(st)) return T(1) / T(9);
  const double x = 18.0 / static_cast<double>(st);
  double e_over_x, d_over_x2;  // E/x and (x - E)/x²
  if (x < 1) {
    // E/x = Σ (-x)^k/(k+1)!, (x - E)/x² = Σ (-x)^k/(k+2)!; 22 terms reach x^22/24! < 1e-23.
    double term = 1, a = 0, b = 0;  // term = (-x)^k / k!
    for (int k = 0; k < 22; ++k) {
      a += term / (k + 1);
      b += term / ((k + 1) * (k + 2));
      term *= -x / (k + 1);
    }
    e_over_x = a;
    d_over_x2 = b;
  } else {
    const double e = -std::expm1(-x);
    e_over_x = e / x;
    d_over_x2 = (x - e) / (x * x);
  }
  return static_cast<T>(e_over_x / (18.0 * d_over_x2));
}

/// G = 12 (J + λ(St) I²) with St = I²/J; J = 0 (dry) gives λ = 1/9.
template <class T>
T g_number(T inertial, T viscous) {
  const T i2 = inertial * inertial;
  const T st = viscous > 0 ? i2 / viscous : std::numeric_limits<T>::infinity();
  return T(12) * (viscous + lambda_st(st) * i2);
}

}  // namespace lbdem::cg
