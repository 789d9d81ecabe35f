// drag_array's PSM runs with the MechSys solid operator (drag.hpp).
#include "drag.hpp"

namespace lbdem::examples::drag_array {

int run_mechsys(const Options& o, const io::Json& s) {
  return run_psm<coupling::SolidMechSys>(o, s);
}

}  // namespace lbdem::examples::drag_array
