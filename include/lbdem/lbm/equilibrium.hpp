#pragma once
// Second-order equilibrium and the Guo, Zheng & Shi (2002, Phys. Rev. E 65:046308) forcing term.
//   f_i^eq = w_i rho (1 + c.u/cs2 + (c.u)^2/(2 cs2^2) - u.u/(2 cs2))
//   S_i    = w_i ((c_i - u)/cs2 + (c_i.u) c_i/cs2^2) . F    (the (1 - omega/2) factor is applied
//                                                            by the collision operator)
// With Guo forcing the velocity is u = (sum_i f_i c_i + F/2)/rho.
#include "lbdem/core/types.hpp"
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/unroll.hpp"

namespace lbdem::lbm {

template <lattice::Lattice L, Real T>
LBDEM_LBM_INLINE T squared_speed(const T (&u)[L::D]) {
  T s = 0;
  for (int a = 0; a < L::D; ++a) s += u[a] * u[a];
  return s;
}

/// f_i^eq for velocity index i; usq = u.u (passed in because every i shares it).
template <lattice::Lattice L, Real T>
LBDEM_LBM_INLINE T equilibrium(int i, T rho, const T (&u)[L::D], T usq) {
  T cu = 0;
  for (int a = 0; a < L::D; ++a) cu += T(L::c[i][a]) * u[a];
  return T(L::w[i]) * rho * (T(1) + T(3) * cu + T(4.5) * cu * cu - T(1.5) * usq);
}

/// Guo source term S_i (without the (1 - omega/2) prefactor).
template <lattice::Lattice L, Real T>
LBDEM_LBM_INLINE T guo_source(int i, const T (&u)[L::D], const T (&F)[L::D]) {
  T cu = 0;
  for (int a = 0; a < L::D; ++a) cu += T(L::c[i][a]) * u[a];
  T s = 0;
  for (int a = 0; a < L::D; ++a)
    s += (T(3) * (T(L::c[i][a]) - u[a]) + T(9) * cu * T(L::c[i][a])) * F[a];
  return T(L::w[i]) * s;
}

}  // namespace lbdem::lbm
