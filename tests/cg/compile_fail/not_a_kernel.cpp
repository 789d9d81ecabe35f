// Must NOT compile: a kernel type without the kernel interface. The test checks the message.
#include "lbdem/cg.hpp"

struct NotAKernel {};

int main() {
  lbdem::cg::CoarseGrain<double, 3, lbdem::cg::XYZ, NotAKernel> cg({0, 0, 0}, {1, 1, 1}, 0.5);
  return static_cast<int>(cg.grid().size());
}
