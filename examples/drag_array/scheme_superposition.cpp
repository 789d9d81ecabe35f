// drag_array's PSM runs with the superposition solid operator (drag.hpp).
#include "drag.hpp"

namespace lbdem::examples::drag_array {

int run_superposition(const Options& o, const io::Json& s) {
  return run_psm<coupling::SolidSuperposition>(o, s);
}

}  // namespace lbdem::examples::drag_array
