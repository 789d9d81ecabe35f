#pragma once
// Coordinates policies: which directions the CG grid resolves. Unresolved directions are averaged
// over the whole domain extent (XZ for a quasi-2D collapse averages across the tank width; Z gives
// depth profiles; Bulk one average over the domain). Names follow MercuryDPM's CG coordinates.
#include <bit>
#include <concepts>

namespace lbdem::cg {

/// Resolved axes of a D-dimensional particle system as a bit mask (bit a set: axis a resolved).
template <int D, unsigned Mask>
struct Axes {
  static_assert(D == 2 || D == 3, "lbdem::cg::Axes: the particle dimension D must be 2 or 3");
  static_assert(Mask < (1u << D), "lbdem::cg::Axes: the mask names an axis the dimension lacks");
  static constexpr int dim = D;
  static constexpr unsigned mask = Mask;
  static constexpr int resolved = std::popcount(Mask);
  static constexpr bool resolves(int axis) { return ((Mask >> axis) & 1u) != 0; }
};

// 3D particle data.
using XYZ = Axes<3, 0b111>;
using XY = Axes<3, 0b011>;
using XZ = Axes<3, 0b101>;  ///< quasi-2D: averaged across y (the tank width)
using YZ = Axes<3, 0b110>;
using X = Axes<3, 0b001>;
using Y = Axes<3, 0b010>;
using Z = Axes<3, 0b100>;  ///< depth profiles
using Bulk = Axes<3, 0>;   ///< one average over the domain
// 2D (disk) data: axes x and y.
using XY2 = Axes<2, 0b11>;
using X2 = Axes<2, 0b01>;
using Y2 = Axes<2, 0b10>;
using Bulk2 = Axes<2, 0>;

/// A coordinates policy: an Axes<D, Mask> (or a type with the same static members).
template <class C>
concept CoordinatesPolicy = requires {
  { C::dim } -> std::convertible_to<int>;
  { C::mask } -> std::convertible_to<unsigned>;
  { C::resolved } -> std::convertible_to<int>;
};

}  // namespace lbdem::cg
