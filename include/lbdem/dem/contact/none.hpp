#pragma once
// The empty choices of the damping, tangential, rolling and twisting slots.
#include "lbdem/dem/contact/slot.hpp"

namespace lbdem::dem {

/// No normal dissipation (elastic).
struct NoDamping : WithoutParameters {
  static constexpr const char* name = "none";
  template <Real T, int D>
  static T coefficient(const pair<T>&, const NormalForce<T>&, const ContactKinematics<T, D>&) {
    return T(0);
  }
  template <Real T>
  static T damping_ratio(const pair<T>&, T, T) {
    return T(0);
  }
};

/// No tangential force (frictionless).
struct NoTangential : WithoutParameters {
  static constexpr const char* name = "none";
  template <Real T, int D>
  static Vec<T, D> force(const pair<T>&, const NormalContact<T>&, const ContactKinematics<T, D>&,
                         NoHistory&) {
    return Vec<T, D>::Zero();
  }
};

/// No rolling resistance.
struct NoRolling : WithoutParameters {
  static constexpr const char* name = "none";
  template <Real T, int D>
  static Ang<T, D> torque(const pair<T>&, const NormalContact<T>&, const ContactKinematics<T, D>&,
                          NoHistory&) {
    return Ang<T, D>::Zero();
  }
};

/// No twisting resistance.
struct NoTwisting : WithoutParameters {
  static constexpr const char* name = "none";
  template <Real T, int D>
  static Ang<T, D> torque(const pair<T>&, const NormalContact<T>&, const ContactKinematics<T, D>&,
                          NoHistory&) {
    return Ang<T, D>::Zero();
  }
};

}  // namespace lbdem::dem
