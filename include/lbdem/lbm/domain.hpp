#pragma once
// The fluid domain: interior size, one condition per face, and an optional solid-mask callback.
// Conditions (all on the ghost layer, independent of the streaming pattern):
//  - periodic: both faces of an axis must be periodic.
//  - no_slip: half-way bounce-back; the wall sits half a cell outside the last fluid cell.
//  - moving_wall(u): bounce-back with the wall-velocity term 2 w_i rho0 c_i.u_w / cs^2 (Ladd
//    1994), rho0 = 1.
//  - free_slip: specular reflection at the same half-way wall (zero normal velocity, zero shear).
//  - velocity(u) / velocity(profile): non-equilibrium extrapolation (Guo, Zheng & Shi 2002,
//    Chin. Phys. 11:366) at the ghost node: f_i(g) = f_i^eq(rho_f, u_g) + f_i^neq(x_f), x_f the
//    first fluid cell inward; the prescribed velocity sits on the ghost node, one cell outside.
//  - pressure(rho): the same extrapolation with rho_g given and u_g = u(x_f).
// Where two faces meet (corner links), the condition with the highest priority wins:
// moving_wall > no_slip > free_slip > velocity/pressure. Solid cells from the callback are
// no-slip bounce-back walls.
#include <array>
#include <functional>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::lbm {

enum class Face { x_lo = 0, x_hi = 1, y_lo = 2, y_hi = 3, z_lo = 4, z_hi = 5 };

struct FaceCondition {
  enum class Kind { periodic, no_slip, moving_wall, free_slip, velocity, pressure };
  using Profile = std::function<std::array<double, 3>(index_t, index_t, index_t)>;

  Kind kind = Kind::periodic;
  std::array<double, 3> velocity{};
  double density = 1.0;
  Profile profile;  ///< velocity(profile): u at ghost node (x, y, z)

  static FaceCondition periodic() { return {}; }
  static FaceCondition no_slip() { return {Kind::no_slip, {}, 1.0, {}}; }
  static FaceCondition moving_wall(std::array<double, 3> u) {
    return {Kind::moving_wall, u, 1.0, {}};
  }
  static FaceCondition free_slip() { return {Kind::free_slip, {}, 1.0, {}}; }
  static FaceCondition velocity_inlet(std::array<double, 3> u) {
    return {Kind::velocity, u, 1.0, {}};
  }
  static FaceCondition velocity_inlet(Profile p) { return {Kind::velocity, {}, 1.0, std::move(p)}; }
  static FaceCondition pressure(double rho) { return {Kind::pressure, {}, rho, {}}; }

  [[nodiscard]] int priority() const {
    switch (kind) {
      case Kind::moving_wall:
        return 4;
      case Kind::no_slip:
        return 3;
      case Kind::free_slip:
        return 2;
      case Kind::velocity:
      case Kind::pressure:
        return 1;
      default:
        return 0;
    }
  }
};

inline const char* face_name(int f) {
  static constexpr const char* names[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  return names[f];
}

template <int D>
struct Domain {
  std::array<index_t, 3> size{1, 1, 1};
  std::array<FaceCondition, 6> faces{};  ///< indexed by Face; periodic by default
  /// Solid interior cells (x, y, z) -> true; empty means no solids.
  std::function<bool(index_t, index_t, index_t)> solid;

  Domain& set(Face f, FaceCondition c) {
    faces[static_cast<std::size_t>(f)] = std::move(c);
    return *this;
  }
  [[nodiscard]] const FaceCondition& face(int axis, int side) const {
    return faces[static_cast<std::size_t>(2 * axis + side)];
  }
  [[nodiscard]] bool periodic(int axis) const {
    return face(axis, 0).kind == FaceCondition::Kind::periodic;
  }
  void validate() const {
    for (int a = 0; a < D; ++a) {
      require(size[static_cast<std::size_t>(a)] >= 1, "domain size along axis ", a, " is ",
              size[static_cast<std::size_t>(a)], "; it must be >= 1");
      const bool p0 = face(a, 0).kind == FaceCondition::Kind::periodic;
      const bool p1 = face(a, 1).kind == FaceCondition::Kind::periodic;
      require(p0 == p1, "face ", face_name(2 * a + (p0 ? 1 : 0)),
              " must be periodic because its opposite face is (periodicity pairs both faces)");
    }
  }
};

}  // namespace lbdem::lbm
