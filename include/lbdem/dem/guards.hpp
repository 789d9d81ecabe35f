#pragma once
// The run-time guards of a DEM system: the initial state (particles inside the domain, no
// overlaps above settings.start_overlap), and every settings.check_interval steps a non-finite
// state, a particle leaving a bounded axis or an overlap above settings.max_overlap.
#include <algorithm>
#include <cstddef>
#include <string_view>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/system_state.hpp"
#include "lbdem/dem/vector_ops.hpp"

namespace lbdem::dem {

/// The start of the cause of a run stopped by the overlap guard (System::settings.max_overlap).
inline constexpr std::string_view overlap_guard_cause = "overlap / radius = ";

/// Whether a StabilityError is the overlap guard's, rather than a non-finite state or a particle
/// leaving the domain.
inline bool stopped_on_overlap(const StabilityError& e) {
  return e.cause().starts_with(overlap_guard_cause);
}

namespace detail {

template <class M>
struct Guards {
  using State = SystemState<M>;
  using T = typename State::T;
  using vec = typename State::vec;

  /// InputError for a particle outside the domain on a non-periodic axis.
  static void check_inside(const State& s) {
    for (index_t i = 0; i < s.particles.size(); ++i) {
      const vec x = s.particles.position(i);
      if (!s.domain_.inside(x)) {
        throw InputError(message("lbdem: particle ", i, " at ", format_vec(x),
                                 " is outside the domain ", format_vec(s.domain_.lo), " – ",
                                 format_vec(s.domain_.hi), " on a non-periodic axis"));
      }
    }
  }

  /// InputError for a pair or a particle and a wall overlapping above settings.start_overlap.
  static void check_start_overlaps(const State& s) {
    const auto& list = s.list_;
    const index_t n = s.particles.size();
    for (index_t i = 0; i < n; ++i) {
      for (index_t k = list.start[std::size_t(i)]; k < list.start[std::size_t(i + 1)]; ++k) {
        const index_t j = list.partner[std::size_t(k)];
        const T ratio = s.overlap(i, j) / std::min(s.radius(i), s.radius(j));
        require(ratio <= s.settings.start_overlap, "particles ", i, " and ", j,
                " overlap at the start by ", ratio,
                " of the smaller radius; allowed <= ", s.settings.start_overlap);
      }
      for (std::size_t w = 0; w < s.walls_.size(); ++w) {
        const auto& wl = s.walls_[w];
        if (!wl.active) continue;
        const vec x = s.particles.position(i);
        const T dist = (x - wl.point).dot(wl.normal);
        if (dist < -s.radius(i)) continue;  // behind a one-sided wall: not in contact
        if (wl.bounded() && (x - dist * wl.normal - wl.point).dot(wl.edge) < 0) continue;
        const T ratio = (s.radius(i) - dist) / s.radius(i);
        require(ratio <= s.settings.start_overlap, "particle ", i, " overlaps wall ", w,
                " at the start by ", ratio,
                " of its radius; allowed <= ", s.settings.start_overlap);
      }
    }
  }

  /// StabilityError on a non-finite state, a particle outside a bounded axis of the domain, or
  /// an overlap above settings.max_overlap.
  static void check_state(const State& s) {
    const auto& p = s.particles;
    const index_t n = p.size();
    for (index_t i = 0; i < n; ++i) {
      const vec x = p.position(i);
      if (!x.allFinite() || !p.velocity(i).allFinite() || !p.omega(i).allFinite())
        throw StabilityError(s.step_, message("particle ", i),
                             "non-finite position, velocity or spin");
      if (!s.domain_.inside(x))
        throw StabilityError(
            s.step_, message("particle ", i, " at ", format_vec(x)),
            message("left the domain ", format_vec(s.domain_.lo), " – ", format_vec(s.domain_.hi)));
    }
    const auto& list = s.list_;
    for (index_t i = 0; i < n; ++i) {
      for (index_t k = list.start[std::size_t(i)]; k < list.start[std::size_t(i + 1)]; ++k) {
        const index_t j = list.partner[std::size_t(k)];
        const T ratio = s.overlap(i, j) / std::min(s.radius(i), s.radius(j));
        if (ratio > s.settings.max_overlap)
          throw StabilityError(
              s.step_, message("particles ", i, " and ", j),
              message(overlap_guard_cause, ratio, " above the limit ", s.settings.max_overlap,
                      " (time step too large or too soft)"));
      }
    }
  }
};

}  // namespace detail
}  // namespace lbdem::dem
