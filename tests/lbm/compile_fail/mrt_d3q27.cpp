// Must not compile: there is no MRT basis for D3Q27 (the message names the alternatives).
#include "lbdem/lbm.hpp"
int main() {
  const lbdem::lbm::MRT<lbdem::lattice::D3Q27, double> op(0.8);
  return op.tau() > 0 ? 0 : 1;
}
