#pragma once
// D2Q9 (Qian, d'Humieres & Lallemand 1992). Ordering as in Lallemand & Luo 2000: rest, the four
// axis directions counter-clockwise from +x, then the four diagonals counter-clockwise from (1,1).
#include "lbdem/lattice/concept.hpp"

namespace lbdem::lattice {

struct D2Q9 {
  static constexpr int D = 2;
  static constexpr int Q = 9;
  static constexpr const char* name = "D2Q9";
  static constexpr double cs2 = 1.0 / 3.0;
  static constexpr int c[Q][D] = {{0, 0}, {1, 0},  {0, 1},   {-1, 0}, {0, -1},
                                  {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  static constexpr double w[Q] = {4.0 / 9,  1.0 / 9,  1.0 / 9,  1.0 / 9, 1.0 / 9,
                                  1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36};
  static constexpr int opposite[Q] = {0, 3, 4, 1, 2, 7, 8, 5, 6};
};
static_assert(check_lattice<D2Q9>());

}  // namespace lbdem::lattice
