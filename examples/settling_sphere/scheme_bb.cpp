// settling_sphere's momentum-exchange bounce-back runs (settling.hpp).
#include "settling.hpp"

namespace lbdem::examples::settling_sphere {

int run_bb(const Options& o, const io::Json& s) {
  return with_real_and_collision(o, [&]<class T, class C>() {
    using namespace coupling;
    if (o.scheme == "bb-ladd") return dispatch<T, C, BounceBack<ForceLadd>>(o, s);
    return dispatch<T, C, BounceBack<ForceWen>>(o, s);
  });
}

}  // namespace lbdem::examples::settling_sphere
