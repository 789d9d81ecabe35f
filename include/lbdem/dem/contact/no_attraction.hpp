#pragma once
// Damping wrapper: NoAttraction<Dm> is the damping slot Dm with the total normal force clamped at
// zero (F_n ≥ 0, as LAMMPS `limit_damping`): the bodies part when the force vanishes. A slot
// whose mix takes an Attraction (TsujiDamping) is calibrated for the clamped contact, so e stays
// exact; with Hooke the clamp makes e slightly larger than the linear value (Schwager & Pöschel
// 2007).
#include "lbdem/dem/contact/slot.hpp"
#include "lbdem/dem/contact/tsuji_damping.hpp"

namespace lbdem::dem {

template <class Dm>
struct NoAttraction : Dm {
  static constexpr bool clamps_attraction = true;
  template <Real T>
  static slot_pair_t<Dm, T> mix(const slot_params_t<Dm, T>& a, const slot_params_t<Dm, T>& b) {
    if constexpr (requires { Dm::mix(a, b, Attraction::clamped); })
      return Dm::mix(a, b, Attraction::clamped);
    else
      return Dm::mix(a, b);
  }
};

}  // namespace lbdem::dem
