#pragma once
// A cube of n cells of side dx, periodic along every axis, as the DEM box and the fluid domain
// that the coupled tests' single-sphere scenes share.
#include "lbdem/dem.hpp"
#include "lbdem/lbm.hpp"

namespace lbdem_test {

inline lbdem::dem::Domain<double, 3> periodic_dem_box(int n, double dx) {
  lbdem::dem::Domain<double, 3> b;
  b.lo = lbdem::Vec<double, 3>::Zero();
  b.hi = lbdem::Vec<double, 3>::Constant(n * dx);
  b.periodic = {true, true, true};
  return b;
}

inline lbdem::lbm::Domain<3> periodic_fluid_domain(int n) {
  lbdem::lbm::Domain<3> d;
  d.size = {n, n, n};
  for (int f = 0; f < 6; ++f) d.set(lbdem::lbm::Face(f), lbdem::lbm::FaceCondition::periodic());
  return d;
}

}  // namespace lbdem_test
