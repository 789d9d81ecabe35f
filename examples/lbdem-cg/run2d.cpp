// lbdem-cg for disks (2D): one instantiation per coordinates choice.
#include "driver.hpp"

namespace lbdem_cg {

int run2d(const Options& o) {
  if (o.coords == "xy") return run_kernel<2, cg::XY2>(o);
  if (o.coords == "x") return run_kernel<2, cg::X2>(o);
  if (o.coords == "y") return run_kernel<2, cg::Y2>(o);
  if (o.coords == "bulk") return run_kernel<2, cg::Bulk2>(o);
  throw lbdem::InputError("lbdem: lbdem-cg: --coords '" + o.coords +
                          "' is not one of xy, x, y, bulk (2D)");
}

}  // namespace lbdem_cg
