// Must not compile: a type without collide() is not a collision operator.
#include "lbdem/lbm.hpp"
struct NotAnOperator {};
int main() {
  lbdem::lbm::Domain<2> d;
  d.size = {4, 4, 1};
  lbdem::lbm::Fluid<lbdem::lattice::D2Q9, double, NotAnOperator> f(d, NotAnOperator{});
  return 0;
}
