#pragma once
// Run-time stability monitor settings. Every `every` steps the fluid scans its cells for a
// non-finite or non-positive density, a non-finite velocity, or a lattice speed above
// `max_speed`; it warns (once) above `warn_speed`. On failure it throws lbdem::StabilityError
// with the step, the cell (x, y, z) and the cause.
// What the caller can read after the throw:
//  - keep_last_good == false (default, no extra memory): the fields are those of the bad step.
//  - keep_last_good == true: the fluid keeps a copy of the populations at each successful check
//    and restores it before throwing, so steps() and every field are those of the last good
//    check (at most `every` steps before the failure). Costs one extra copy of f.
#include <cmath>

namespace lbdem::lbm {

struct MonitorSettings {
  long every = 100;         ///< check interval in steps; 0 disables the monitor
  double warn_speed = 0.1;  ///< warn above this lattice speed (Ma = u sqrt(3) ~ 0.17)
  /// Error above this lattice speed: Ma = |u|/cs = 0.5, far beyond the low-Mach regime the
  /// second-order equilibrium is valid in (errors ~ Ma^2), and close to where it loses
  /// positivity.
  double max_speed = 0.5 / std::sqrt(3.0);
  bool keep_last_good = false;
};

}  // namespace lbdem::lbm
