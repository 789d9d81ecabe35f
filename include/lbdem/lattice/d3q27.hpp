#pragma once
// D3Q27: the full tensor product of {-1,0,1}^3. Ordering: rest, 6 faces, 12 edges (as D3Q19),
// then the 8 corners, each followed by its opposite's partner so opposite() stays simple.
#include "lbdem/lattice/concept.hpp"

namespace lbdem::lattice {

struct D3Q27 {
  static constexpr int D = 3;
  static constexpr int Q = 27;
  static constexpr const char* name = "D3Q27";
  static constexpr double cs2 = 1.0 / 3.0;
  static constexpr int c[Q][D] = {
      {0, 0, 0},   {1, 0, 0},   {-1, 0, 0}, {0, 1, 0},   {0, -1, 0},  {0, 0, 1},  {0, 0, -1},
      {1, 1, 0},   {-1, 1, 0},  {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},   {-1, 0, 1}, {1, 0, -1},
      {-1, 0, -1}, {0, 1, 1},   {0, -1, 1}, {0, 1, -1},  {0, -1, -1}, {1, 1, 1},  {-1, -1, -1},
      {1, 1, -1},  {-1, -1, 1}, {1, -1, 1}, {-1, 1, -1}, {-1, 1, 1},  {1, -1, -1}};
  static constexpr double w[Q] = {8.0 / 27,  2.0 / 27,  2.0 / 27,  2.0 / 27,  2.0 / 27,  2.0 / 27,
                                  2.0 / 27,  1.0 / 54,  1.0 / 54,  1.0 / 54,  1.0 / 54,  1.0 / 54,
                                  1.0 / 54,  1.0 / 54,  1.0 / 54,  1.0 / 54,  1.0 / 54,  1.0 / 54,
                                  1.0 / 54,  1.0 / 216, 1.0 / 216, 1.0 / 216, 1.0 / 216, 1.0 / 216,
                                  1.0 / 216, 1.0 / 216, 1.0 / 216};
  static constexpr int opposite[Q] = {0,  2,  1,  4,  3,  6,  5,  10, 9,  8,  7,  14, 13, 12,
                                      11, 18, 17, 16, 15, 20, 19, 22, 21, 24, 23, 26, 25};
};
static_assert(check_lattice<D3Q27>());

}  // namespace lbdem::lattice
