#pragma once
// The model type of a DEM system (real type, dimension, contact law, time integration) and its
// run-time settings.
#include <concepts>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/integrator.hpp"

namespace lbdem::dem {

/// A DEM model: real type, dimension (2: disks, 3: spheres), contact law and time integration
/// (integrator.hpp: VelocityVerlet, or ShadowCorrectedVerlet for energy-exact elastic gases).
template <Real T, int D, class Law, class Integrator = VelocityVerlet>
struct Model {
  using real = T;
  static constexpr int dim = D;
  using contact_law = Law;
  using integrator = Integrator;
};

template <class M>
concept DemModel = requires {
  typename M::real;
  typename M::contact_law;
  { M::dim } -> std::convertible_to<int>;
}
&&Real<typename M::real> && (M::dim == 2 || M::dim == 3);

/// Run-time checks and tolerances.
template <Real T>
struct Settings {
  T skin = T(-1);               ///< Verlet skin; negative: 0.2 × the largest radius
  long check_interval = 100;    ///< steps between state checks (0: never)
  T max_overlap = T(0.1);       ///< run-time limit of δ / min(R_i, R_j)
  T start_overlap = T(1e-3);    ///< allowed δ / min(R_i, R_j) in the initial state
  bool warn_small_step = true;  ///< warn when Δt is above the law's advised step (t_c / 20)
};

}  // namespace lbdem::dem
