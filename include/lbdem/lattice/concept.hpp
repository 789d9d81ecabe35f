#pragma once
// The Lattice concept: what every velocity set must provide, and compile-time checks of the
// properties every kernel relies on (weights sum to one, opposites pair up, rest velocity first).
#include <array>
#include <concepts>
#include <cstddef>

namespace lbdem::lattice {

// Each requirement is its own named concept so that a failed check names what is missing.
template <class L>
concept HasDimensionAndSize = requires {
  { L::D } -> std::convertible_to<int>;
  { L::Q } -> std::convertible_to<int>;
}
&&(L::D == 2 || L::D == 3) && (L::Q > L::D);

template <class L>
concept HasVelocitiesWeightsOpposites = requires {
  // c[i][a]: component a of velocity i; w[i]: weight; opposite[i]: index of -c[i]; cs2: c_s^2.
  { L::c[0][0] } -> std::convertible_to<int>;
  { L::w[0] } -> std::convertible_to<double>;
  { L::opposite[0] } -> std::convertible_to<int>;
  { L::cs2 } -> std::convertible_to<double>;
};

/// A lattice (velocity set): static constexpr D, Q, c[Q][D], w[Q], opposite[Q], cs2, name.
template <class L>
concept Lattice = HasDimensionAndSize<L> && HasVelocitiesWeightsOpposites<L>;

namespace detail {
template <class L>
consteval bool weights_sum_to_one() {
  double s = 0;
  for (int i = 0; i < L::Q; ++i) s += L::w[i];
  return s > 1 - 1e-14 && s < 1 + 1e-14;
}
template <class L>
consteval bool opposites_pair_up() {
  for (int i = 0; i < L::Q; ++i) {
    const int o = L::opposite[i];
    if (o < 0 || o >= L::Q || L::opposite[o] != i) return false;
    for (int a = 0; a < L::D; ++a)
      if (L::c[o][a] != -L::c[i][a]) return false;
  }
  return true;
}
template <class L>
consteval bool rest_velocity_first() {
  for (int a = 0; a < L::D; ++a)
    if (L::c[0][a] != 0) return false;
  return true;
}
template <class L>
consteval bool velocities_are_distinct_unit_steps() {
  for (int i = 0; i < L::Q; ++i) {
    for (int a = 0; a < L::D; ++a)
      if (L::c[i][a] < -1 || L::c[i][a] > 1) return false;
    for (int j = 0; j < i; ++j) {
      bool same = true;
      for (int a = 0; a < L::D; ++a) same = same && L::c[i][a] == L::c[j][a];
      if (same) return false;
    }
  }
  return true;
}
}  // namespace detail

/// Checks a lattice definition at compile time; each failure says which property is broken.
template <Lattice L>
consteval bool check_lattice() {
  static_assert(detail::weights_sum_to_one<L>(), "lbdem lattice: the weights w[i] must sum to 1");
  static_assert(detail::opposites_pair_up<L>(),
                "lbdem lattice: opposite[i] must be the index of -c[i], and opposite of it i");
  static_assert(detail::rest_velocity_first<L>(),
                "lbdem lattice: c[0] must be the rest velocity (kernels treat it specially)");
  static_assert(detail::velocities_are_distinct_unit_steps<L>(),
                "lbdem lattice: velocities must be distinct with components in {-1, 0, 1} "
                "(streaming uses one ghost layer)");
  return true;
}

}  // namespace lbdem::lattice
