#pragma once
// Plane walls. A wall is the half-space boundary {x : (x − p)·n = 0} acting on particles on its
// +n side; it translates rigidly with velocity u (p += u dt). An optional edge makes it a
// half-plane: it acts only where (c − p)·edge ≥ 0 at the contact point c, which is how a gate is
// lifted (edge = +z, u = lift speed: the bottom edge p rises and opens a gap under the gate).
// Particle–wall contacts use the model's contact law with the pair (particle material, wall
// material), the wall of infinite mass and radius.
#include <cmath>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::dem {

template <Real T, int D>
struct Wall {
  Vec<T, D> point = Vec<T, D>::Zero();
  Vec<T, D> normal = Vec<T, D>::Unit(D - 1);  ///< unit, pointing into the particle side
  Vec<T, D> velocity = Vec<T, D>::Zero();
  Vec<T, D> edge = Vec<T, D>::Zero();  ///< zero: unbounded plane; else unit in-plane direction
  int material = 0;
  bool active = true;

  [[nodiscard]] bool bounded() const { return edge.squaredNorm() > T(0); }

  /// Validates the wall and normalises its normal and edge.
  void normalize(int id) {
    const T nn = normal.norm();
    require(nn > T(0) && std::isfinite(nn), "wall ", id,
            ": normal must be a finite non-zero vector");
    normal /= nn;
    if (bounded()) {
      edge.normalize();
      require(std::abs(edge.dot(normal)) < T(1e-9), "wall ", id,
              ": edge direction must lie in the wall plane (edge·normal = ", edge.dot(normal), ")");
    }
  }
};

}  // namespace lbdem::dem
