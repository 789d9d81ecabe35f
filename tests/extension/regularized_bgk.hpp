#pragma once
// A collision operator defined outside lbdem, in one file: regularized BGK (Latt & Chopard 2006,
// Math. Comput. Simul. 72:165). Before relaxing, the non-equilibrium part is projected onto the
// second-order Hermite moments, which carry the viscous stress:
//   Π^neq_ab = Σ_i c_ia c_ib (f_i − f_i^eq),
//   f_i ← f_i^eq + (1 − ω) w_i/(2 c_s⁴) Q_iab Π^neq_ab + (1 − ω/2) S_i,  Q_iab = c_ia c_ib − c_s²
//   δ_ab,
// so the ghost (higher-order) moments are set to zero each step. The shear viscosity is BGK's,
// ν = c_s² (τ − ½). The forcing source S_i (Guo's, when the fluid has one) is added as with BGK.
#include "lbdem/core/error.hpp"
#include "lbdem/lbm/collision/concept.hpp"
#include "lbdem/lbm/equilibrium.hpp"

namespace extension {

template <lbdem::lattice::Lattice L, lbdem::Real T>
class RegularizedBGK {
 public:
  static constexpr const char* name = "regularized-bgk";
  using lattice_type = L;
  using real_type = T;

  explicit RegularizedBGK(double tau) : tau_(T(tau)), omega_(T(1.0 / tau)) {
    lbdem::require(tau > 0.5, "RegularizedBGK: tau = ", tau, " must be > 1/2");
  }
  [[nodiscard]] T tau() const { return tau_; }
  [[nodiscard]] T omega() const { return omega_; }

  template <bool Sourced>
  void collide(T (&f)[L::Q], T rho, const T (&u)[L::D], const T (&S)[L::Q], T omega) const {
    constexpr int D = L::D;
    T feq[L::Q];
    lbdem::lbm::equilibria<L, T>(rho, u, feq);
    T pi[D][D] = {};
    for (int i = 0; i < L::Q; ++i)
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) pi[a][b] += T(L::c[i][a] * L::c[i][b]) * (f[i] - feq[i]);
    const T cs2 = T(1) / T(3);
    for (int i = 0; i < L::Q; ++i) {
      T qpi = 0;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
          qpi += (T(L::c[i][a] * L::c[i][b]) - (a == b ? cs2 : T(0))) * pi[a][b];
      f[i] = feq[i] + (T(1) - omega) * T(L::w[i]) * T(4.5) * qpi;  // 1/(2 c_s⁴) = 9/2
      if constexpr (Sourced) f[i] += (T(1) - T(0.5) * omega) * S[i];
    }
  }

 private:
  T tau_;
  T omega_;
};

}  // namespace extension
