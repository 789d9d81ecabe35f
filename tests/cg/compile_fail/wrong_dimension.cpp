// Must NOT compile: 3D coordinates for 2D particles. The test checks the static_assert message.
#include "lbdem/cg.hpp"

int main() {
  lbdem::cg::CoarseGrain<double, 2, lbdem::cg::XYZ, lbdem::cg::Box> cg({0, 0}, {1, 1}, 0.5);
  return static_cast<int>(cg.grid().size());
}
