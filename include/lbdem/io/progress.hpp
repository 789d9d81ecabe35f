#pragma once
// A progress line for long runs, printed at most every `interval` seconds of wall time:
//
//   io::Progress progress(n_steps, {.interval = 10, .cells = nx * ny * nz});
//   for (step = 1; step <= n_steps; ++step) { ...; progress.update(step, step * dt); }
//   progress.finish(n_steps, t);
//
//   step 1200/10000 (12.0 %)  t = 0.06 s  wall 30.2 s  ETA 3.7 min  39.7 steps/s  12.3 MLUPS
//
// update() costs one clock read per call; the line goes to the chosen stream (stderr by
// default, so that stdout stays clean for results).
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <ostream>
#include <string>

#include "lbdem/core/error.hpp"

namespace lbdem::io {

struct ProgressOptions {
  double interval = 10.0;  // seconds of wall time between lines
  double cells = 0.0;      // fluid cells per step: adds MLUPS when > 0
  double particles = 0.0;  // particles per step: adds particle-steps/s when > 0
  std::ostream* out = &std::cerr;
  std::function<double()> clock = {};  // wall seconds; default steady_clock (tests inject one)
};

class Progress {
 public:
  explicit Progress(long long total_steps, ProgressOptions opt = {})
      : total_(total_steps), opt_(std::move(opt)) {
    require(total_steps >= 0, "progress: total steps = ", total_steps, " must be >= 0");
    require(opt_.interval >= 0.0, "progress: interval = ", opt_.interval, " s must be >= 0");
    require(opt_.out != nullptr, "progress: output stream is null");
    if (!opt_.clock) {
      opt_.clock = [] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
            .count();
      };
    }
    start_ = last_ = opt_.clock();
  }

  /// Prints a line if `interval` has passed since the last one; returns whether it printed.
  bool update(long long step, double sim_time) {
    const double now = opt_.clock();
    if (now - last_ < opt_.interval) return false;
    last_ = now;
    *opt_.out << line(step, sim_time, now) << '\n';
    return true;
  }
  /// Prints the final line unconditionally.
  void finish(long long step, double sim_time) {
    *opt_.out << line(step, sim_time, opt_.clock()) << " (done)\n";
  }

  /// The text of a progress line at wall time `now`.
  [[nodiscard]] std::string line(long long step, double sim_time, double now) const {
    const double wall = now - start_;
    const double rate = wall > 0.0 ? static_cast<double>(step) / wall : 0.0;
    // Appended piecewise: GCC 12 gives a false -Wrestrict on "literal" + std::string chains.
    std::string s = "step ";
    s += std::to_string(step);
    if (total_ > 0) {
      s += '/';
      s += std::to_string(total_);
      s += fmt(" (%.1f %%)", 100.0 * static_cast<double>(step) / static_cast<double>(total_));
    }
    s += fmt("  t = %.6g s", sim_time);
    s += "  wall ";
    s += duration(wall);
    if (total_ > 0 && rate > 0.0 && step < total_) {
      s += "  ETA ";
      s += duration(static_cast<double>(total_ - step) / rate);
    }
    s += fmt("  %.4g steps/s", rate);
    if (opt_.cells > 0.0) s += fmt("  %.4g MLUPS", rate * opt_.cells / 1e6);
    if (opt_.particles > 0.0) s += fmt("  %.4g particle-steps/s", rate * opt_.particles);
    return s;
  }

 private:
  static std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
  }
  static std::string duration(double s) {
    if (s < 120.0) return fmt("%.1f s", s);
    if (s < 7200.0) return fmt("%.1f min", s / 60.0);
    return fmt("%.2f h", s / 3600.0);
  }

  long long total_;
  ProgressOptions opt_;
  double start_ = 0.0;
  double last_ = 0.0;
};

}  // namespace lbdem::io
