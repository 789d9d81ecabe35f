#pragma once
// The flat material record: the parameters of every built-in contact-law slot in one struct.
// Each built-in slot reads the fields it needs (its `from`); a law's own material,
// MaterialOf<Law, T> (contact_law.hpp), holds one parameter block per slot instead and is what a
// slot defined outside lbdem reads. Mixing rules belong to the slots (dem/contact/*.hpp); the
// pairs are precomputed in a symmetric table (pair_table.hpp).
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::dem {

template <Real T>
struct Material {
  T density = T(2500);       ///< kg/m³ (2D: mass per unit thickness = ρ π r²)
  T stiffness = T(0);        ///< Hooke normal stiffness k_n (N/m; 2D: N/m per m)
  T youngs_modulus = T(0);   ///< Hertz / Mindlin E (Pa); +inf for a rigid body
  T poisson_ratio = T(0.3);  ///< ν in (−1, 0.5]
  T restitution = T(0.5);    ///< normal coefficient of restitution e in (0, 1]
  T damping_ratio = T(-1);   ///< if ≥ 0, Hooke ζ used instead of e (must be < 1)
  T friction = T(0.5);       ///< Coulomb sliding friction μ ≥ 0
  T tangential_stiffness_ratio = T(2) / T(7);  ///< k_t / k_n for the linear tangential spring
  T tangential_damping_ratio = T(0);           ///< γ_t / γ_n
  T rolling_friction = T(0);                   ///< SDS rolling slider μ_r (dimensionless) ≥ 0
  T rolling_stiffness_ratio = T(0);            ///< SDS k_r / k_n (k_n the normal contact stiffness)
  T rolling_damping_ratio = T(0);              ///< SDS γ_r / γ_n
};

/// Refuses a flat material with any field out of range, whichever law reads it.
template <Real T>
void validate_material(const Material<T>& m, int id) {
  require(m.density > 0 && std::isfinite(m.density), "material ", id, ": density = ", m.density,
          " must be finite and > 0");
  require(m.stiffness >= 0, "material ", id, ": stiffness = ", m.stiffness, " must be >= 0");
  require(m.youngs_modulus >= 0, "material ", id, ": youngs_modulus = ", m.youngs_modulus,
          " must be >= 0");
  require(m.poisson_ratio > -1 && m.poisson_ratio <= T(0.5), "material ", id,
          ": poisson_ratio = ", m.poisson_ratio, " must be in (-1, 0.5]");
  require(m.restitution > 0 && m.restitution <= 1, "material ", id,
          ": restitution = ", m.restitution, " must be in (0, 1]");
  require(
      m.damping_ratio < 1, "material ", id, ": damping_ratio = ", m.damping_ratio,
      " makes the contact overdamped; allowed range [0, 1) (negative: derive from restitution)");
  require(m.friction >= 0, "material ", id, ": friction = ", m.friction, " must be >= 0");
  require(m.tangential_stiffness_ratio >= 0, "material ", id,
          ": tangential_stiffness_ratio = ", m.tangential_stiffness_ratio, " must be >= 0");
  require(m.tangential_damping_ratio >= 0, "material ", id,
          ": tangential_damping_ratio = ", m.tangential_damping_ratio, " must be >= 0");
  require(m.rolling_friction >= 0 && m.rolling_stiffness_ratio >= 0 && m.rolling_damping_ratio >= 0,
          "material ", id, ": rolling parameters must be >= 0 (got mu_r = ", m.rolling_friction,
          ", k_r/k_n = ", m.rolling_stiffness_ratio, ", g_r/g_n = ", m.rolling_damping_ratio, ")");
}

}  // namespace lbdem::dem
