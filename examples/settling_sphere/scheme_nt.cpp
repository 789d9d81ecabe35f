// settling_sphere's PSM runs with the Noble–Torczynski solid operator (settling.hpp).
#include "settling.hpp"

namespace lbdem::examples::settling_sphere {

int run_nt(const Options& o, const io::Json& s) {
  return with_real_and_collision(o, [&]<class T, class C>() {
    using namespace coupling;
    if (o.weighting == "linear")
      return dispatch<T, C, Psm<PlaneCut, WeightLinear, SolidNobleTorczynski>>(o, s);
    return dispatch<T, C, Psm<PlaneCut, WeightTau, SolidNobleTorczynski>>(o, s);
  });
}

}  // namespace lbdem::examples::settling_sphere
