// drag_array's PSM runs with the Noble–Torczynski solid operator (drag.hpp).
#include "drag.hpp"

namespace lbdem::examples::drag_array {

int run_nt(const Options& o, const io::Json& s) {
  return run_psm<coupling::SolidNobleTorczynski>(o, s);
}

}  // namespace lbdem::examples::drag_array
