#pragma once
// The parameter of LAMMPS's dashpot slots (mass_velocity_damping.hpp, viscoelastic_damping.hpp):
// one coefficient γ_n ≥ 0 per material, mixed by the geometric mean. A slot derives from it and
// adds its name and its coefficient η_n.
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem::detail {

struct GammaNParameter {
  template <Real T>
  struct params {
    T gamma_n = T(0);  ///< γ_n (the deriving slot gives its unit)
  };
  template <Real T>
  struct pair {
    T gamma_n = 0;
  };
  template <Real T>
  static void check(const params<T>& p, int id) {
    require(p.gamma_n >= 0 && std::isfinite(p.gamma_n), "material ", id, ": gamma_n = ", p.gamma_n,
            " must be finite and >= 0");
  }
  template <Real T>
  static pair<T> mix(const params<T>& a, const params<T>& b) {
    return {geometric_mean(a.gamma_n, b.gamma_n)};
  }
};

}  // namespace lbdem::dem::detail
