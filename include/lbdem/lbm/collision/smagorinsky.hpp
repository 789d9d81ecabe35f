#pragma once
// Smagorinsky large-eddy wrapper around any collision operator (Hou, Sterling, Chen & Doolen
// 1996, Fields Inst. Commun. 6:151). The eddy viscosity nu_t = (C Delta)^2 |S| with |S| from the
// local non-equilibrium momentum flux Pi = sum_i c_i c_i (f_i - f_i^eq) gives, solved for the
// effective relaxation time in closed form (Delta = 1 lattice cell),
//   tau_eff = (tau + sqrt(tau^2 + 18 C^2 Qn / rho)) / 2,   Qn = sqrt(2 Pi:Pi).
// The inner operator then collides with omega = 1/tau_eff. C = 0 reproduces the inner operator.
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/lbm/collision/concept.hpp"
#include "lbdem/lbm/equilibrium.hpp"
#include "lbdem/lbm/unroll.hpp"

namespace lbdem::lbm {

template <class Inner>
class Smagorinsky {
  using L = typename Inner::lattice_type;
  using T = typename Inner::real_type;
  static_assert(
      CollisionOperator<Inner, L, T>,
      "lbdem::lbm::Smagorinsky<Inner>: Inner must be a collision operator (BGK, TRT, MRT)");

 public:
  static constexpr const char* name = "smagorinsky";
  using lattice_type = L;
  using real_type = T;

  explicit Smagorinsky(Inner inner, double c_smag = 0.1) : inner_(inner), c2_(T(c_smag * c_smag)) {
    require(c_smag >= 0 && c_smag < 1, "Smagorinsky constant C = ", c_smag,
            " must lie in [0, 1) (typical values 0.1-0.2)");
  }
  [[nodiscard]] T tau() const { return inner_.tau(); }
  [[nodiscard]] T omega() const { return inner_.omega(); }
  [[nodiscard]] const Inner& inner() const { return inner_; }

  /// The effective relaxation time for this cell's populations.
  [[nodiscard]] LBDEM_LBM_INLINE T effective_tau(const T (&f)[L::Q], T rho, const T (&u)[L::D],
                                                 T tau0) const {
    const T usq = squared_speed<L, T>(u);
    T pi[L::D][L::D] = {};
    lbm::detail::unroll<L::Q>([&](auto i) {
      const T neq = f[i] - equilibrium<L, T>(i, rho, u, usq);
      for (int a = 0; a < L::D; ++a)
        for (int b = 0; b < L::D; ++b) pi[a][b] += T(L::c[i][a] * L::c[i][b]) * neq;
    });
    T pp = 0;
    for (int a = 0; a < L::D; ++a)
      for (int b = 0; b < L::D; ++b) pp += pi[a][b] * pi[a][b];
    const T qn = std::sqrt(T(2) * pp);
    return T(0.5) * (tau0 + std::sqrt(tau0 * tau0 + T(18) * c2_ * qn / rho));
  }

  template <bool Forced>
  LBDEM_LBM_INLINE void collide(T (&f)[L::Q], T rho, const T (&u)[L::D], const T (&F)[L::D],
                                T omega) const {
    const T tau_eff = effective_tau(f, rho, u, T(1) / omega);
    inner_.template collide<Forced>(f, rho, u, F, T(1) / tau_eff);
  }

 private:
  Inner inner_;
  T c2_;
};

}  // namespace lbdem::lbm
