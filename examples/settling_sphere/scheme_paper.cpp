// settling_sphere's runs of the paper's configuration (solver::PaperModel; settling.hpp).
#include "settling.hpp"

namespace lbdem::examples::settling_sphere {

int run_paper(const Options& o, const io::Json& s) {
  require(o.geometry == "box",
          "--scheme paper runs in the box geometry (its model takes one DEM step per fluid step "
          "and u_s of the previous step); got --geometry ",
          o.geometry);
  require(o.collision == "bgk", "--scheme paper uses BGK in MechSys's LES; got --collision ",
          o.collision);
  return with_real(o.real, [&]<class T>() {
    using P = solver::PaperModel<T, D3Q19>;
    return run<P>(o, s, [](double tau) { return P::make_collision(tau); });
  });
}

}  // namespace lbdem::examples::settling_sphere
