#pragma once
// Raw CG sums per RVE, after the kernel's finalize step all densities (per unit volume):
//   vol = Σ V_p ψ (= φ), mass = Σ m_p ψ (= ρ), num = Σ ψ (number density), rad = Σ r_p ψ,
//   contacts = Σ n_p ψ (n_p: force-carrying particle contacts of p), mom = Σ m_p v_p ψ,
//   nv = Σ v_p ψ, nv2 = Σ |v_p|² ψ, mvv = Σ m_p v_p ⊗ v_p ψ (momentum flux),
//   sc = Σ_contacts f ⊗ b ∫ψ over the branch line (contact stress), and the position moments
//   Σ x ψ, Σ x⊗x ψ, Σ v⊗x ψ (and the same mass-weighted) that remove the resolved mean shear
//   from the velocity fluctuations.
// Accumulated in double whatever the particle real type: the kinetic stress is the difference
// mvv - ρ V ⊗ V, and that must not lose the fluctuations to rounding.
#include <vector>

#include "lbdem/cg/grid.hpp"

namespace lbdem::cg {

template <int D>
struct RawLayout {
  static constexpr index_t vol = 0, mass = 1, num = 2, rad = 3, contacts = 4, mom = 5, nv = mom + D,
                           nv2 = nv + D, mvv = nv2 + 1, sc = mvv + D * D,
                           // position moments, to take the mean shear out of the fluctuations
      nx = sc + D * D,    // Σ x ψ
      nxx = nx + D,       // Σ x ⊗ x ψ
      nvx = nxx + D * D,  // Σ v ⊗ x ψ
      mx = nvx + D * D,   // Σ m x ψ
      mxx = mx + D,       // Σ m x ⊗ x ψ
      mvx = mxx + D * D,  // Σ m v ⊗ x ψ
      size = mvx + D * D;
};

template <int D>
struct RawFields {
  using L = RawLayout<D>;
  Grid<D> grid;
  std::vector<double> data;  ///< cell-major: data[cell * L::size + component]

  [[nodiscard]] double get(index_t cell, index_t comp) const { return data[cell * L::size + comp]; }
  [[nodiscard]] double phi(index_t c) const { return get(c, L::vol); }
  [[nodiscard]] double rho(index_t c) const { return get(c, L::mass); }
  [[nodiscard]] double number(index_t c) const { return get(c, L::num); }
  [[nodiscard]] double momentum(index_t c, int a) const { return get(c, L::mom + a); }
  [[nodiscard]] double contact_stress(index_t c, int a, int b) const {
    return get(c, L::sc + a * D + b);
  }
  [[nodiscard]] double momentum_flux(index_t c, int a, int b) const {
    return get(c, L::mvv + a * D + b);
  }
};

}  // namespace lbdem::cg
