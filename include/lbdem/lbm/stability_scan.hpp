#pragma once
// The stability monitor's scan (MonitorSettings, monitor.hpp): every cell's density and velocity
// against the failure causes, in parallel over the fluid's runs of cells, and the sentence a
// StabilityError gives for the first failing cell. Fluid::check() restores and throws.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/lbm/monitor.hpp"

namespace lbdem::lbm {

/// Why a cell fails the monitor, in the order the scan tests them.
enum class Instability {
  none,
  density_not_finite,
  density_not_positive,
  velocity_not_finite,
  too_fast
};

template <Real T>
struct StabilityScan {
  index_t bad_cell = -1;                  ///< the first failing cell in run order, or −1
  Instability cause = Instability::none;  ///< why it fails
  T value = 0;                            ///< its density, or its speed (too_fast)
  T max_speed = 0;                        ///< the largest lattice speed of the healthy cells
  index_t max_at = -1;                    ///< where it is
};

/// One cell's verdict: density rho, speed |u| = speed.
template <Real T>
Instability judge_cell(T rho, T speed, T max_speed) {
  if (!std::isfinite(rho)) return Instability::density_not_finite;
  if (rho <= 0) return Instability::density_not_positive;
  if (!std::isfinite(speed)) return Instability::velocity_not_finite;
  if (speed > max_speed) return Instability::too_fast;
  return Instability::none;
}

/// Scans runs (each with begin, end) of cells; macro(c) returns the cell's rho and u[0..D).
/// Threads take whole runs and the results combine in run order, so the verdict and the
/// maximum do not depend on the thread count.
template <Real T, int D, class Runs, class MacroOf>
StabilityScan<T> scan_stability(const Runs& runs, index_t work, T max_speed, MacroOf&& macro) {
  const auto nr = static_cast<index_t>(runs.size());
  std::vector<StabilityScan<T>> per_run(static_cast<std::size_t>(nr));
  parallel_for_work(nr, work, [&](index_t r) {
    const auto& run = runs[static_cast<std::size_t>(r)];
    StabilityScan<T>& out = per_run[static_cast<std::size_t>(r)];
    for (index_t c = run.begin; c < run.end; ++c) {
      const auto m = macro(c);
      T u2 = 0;
      for (int a = 0; a < D; ++a)
        u2 += m.u[static_cast<std::size_t>(a)] * m.u[static_cast<std::size_t>(a)];
      const T s = std::sqrt(u2);
      const Instability why = judge_cell(T(m.rho), s, max_speed);
      if (why != Instability::none) {
        out.bad_cell = c, out.cause = why;
        out.value = why == Instability::too_fast ? s : T(m.rho);
        return;
      }
      if (s > out.max_speed) out.max_speed = s, out.max_at = c;
    }
  });
  StabilityScan<T> all;
  for (const StabilityScan<T>& r : per_run) {
    if (r.cause != Instability::none) {
      all.bad_cell = r.bad_cell, all.cause = r.cause, all.value = r.value;
      return all;
    }
    if (r.max_speed > all.max_speed) all.max_speed = r.max_speed, all.max_at = r.max_at;
  }
  return all;
}

/// The cause of a failing cell, as a StabilityError says it.
inline std::string describe(Instability why, double value, const MonitorSettings& m) {
  switch (why) {
    case Instability::density_not_finite:
      return "density is not finite";
    case Instability::density_not_positive:
      return message("density ", value, " is not positive");
    case Instability::velocity_not_finite:
      return "velocity is not finite";
    case Instability::too_fast:
      return message("lattice speed |u| = ", value, " exceeds the limit ", m.max_speed,
                     " (Ma = ", value * std::sqrt(3.0),
                     "); lower the velocity or raise the resolution/tau");
    case Instability::none:
      break;
  }
  return "no instability";
}

}  // namespace lbdem::lbm
