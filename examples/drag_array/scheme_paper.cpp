// drag_array's runs of the paper's configuration (solver::PaperModel's fluid and coupling;
// drag.hpp).
#include "drag.hpp"
#include "lbdem/solver/paper_model.hpp"

namespace lbdem::examples::drag_array {

int run_paper(const Options& o, const io::Json& s) {
  return with_real(o.real, [&]<class T>() {
    using P = solver::PaperModel<T, D3Q19>;
    return run<T, typename P::collision, typename P::coupling, typename P::forcing,
               typename P::limiter>(o, s, P::make_collision(o.tau));
  });
}

}  // namespace lbdem::examples::drag_array
