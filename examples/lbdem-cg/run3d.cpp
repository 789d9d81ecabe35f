// lbdem-cg for spheres (3D): one instantiation per coordinates choice.
#include "driver.hpp"

namespace lbdem_cg {

int run3d(const Options& o) {
  if (o.coords == "xyz") return run_kernel<3, cg::XYZ>(o);
  if (o.coords == "xz") return run_kernel<3, cg::XZ>(o);
  if (o.coords == "xy") return run_kernel<3, cg::XY>(o);
  if (o.coords == "yz") return run_kernel<3, cg::YZ>(o);
  if (o.coords == "z") return run_kernel<3, cg::Z>(o);
  if (o.coords == "y") return run_kernel<3, cg::Y>(o);
  if (o.coords == "x") return run_kernel<3, cg::X>(o);
  if (o.coords == "bulk") return run_kernel<3, cg::Bulk>(o);
  throw lbdem::InputError("lbdem: lbdem-cg: --coords '" + o.coords +
                          "' is not one of xyz, xz, xy, yz, z, y, x, bulk (3D)");
}

}  // namespace lbdem_cg
