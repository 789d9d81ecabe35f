#pragma once
// D3Q19. Ordering as in d'Humieres et al. 2002 (Phil. Trans. R. Soc. A 360:437): rest, the six
// axis directions (+x,-x,+y,-y,+z,-z), then the twelve edge diagonals in xy, xz, yz pairs.
#include "lbdem/lattice/concept.hpp"

namespace lbdem::lattice {

struct D3Q19 {
  static constexpr int D = 3;
  static constexpr int Q = 19;
  static constexpr const char* name = "D3Q19";
  static constexpr double cs2 = 1.0 / 3.0;
  static constexpr int c[Q][D] = {{0, 0, 0},   {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},  {0, -1, 0},
                                  {0, 0, 1},   {0, 0, -1}, {1, 1, 0},  {-1, 1, 0}, {1, -1, 0},
                                  {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                                  {0, 1, 1},   {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
  static constexpr double w[Q] = {1.0 / 3,  1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18,
                                  1.0 / 18, 1.0 / 18, 1.0 / 36, 1.0 / 36, 1.0 / 36,
                                  1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36,
                                  1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36};
  static constexpr int opposite[Q] = {0, 2,  1,  4,  3,  6,  5,  10, 9, 8,
                                      7, 14, 13, 12, 11, 18, 17, 16, 15};
};
static_assert(check_lattice<D3Q19>());

}  // namespace lbdem::lattice
