#pragma once
// The elastic frictionless gas shared by the fast energy tests and their long validations
// (the scene: include/lbdem/scenes/elastic_gas.hpp).
#include "lbdem/scenes/elastic_gas.hpp"

namespace lbdem_dem_test {

// The largest relative energy error at contact-free instants over `collisions` per particle at
// Δt = t_c / steps_per_tc (dem::elastic_gas_energy).
template <class Integrator = lbdem::dem::VelocityVerlet, int D = 2,
          class Normal = lbdem::dem::Hooke>
double gas_energy_error(double steps_per_tc, double collisions) {
  return lbdem::dem::elastic_gas_energy<Integrator, D, Normal>(steps_per_tc, collisions,
                                                               [](double, double) {});
}

}  // namespace lbdem_dem_test
