#pragma once
// Contact time and step limits of a system: the smallest over the material pairs present
// (particle–particle and particle–wall), each from the law's normal slot (its step_limit), for
// the lightest and smallest bodies of each material; and the time-step check built on it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/model.hpp"
#include "lbdem/dem/pair_table.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/dem/wall.hpp"

namespace lbdem::dem {

/// Contact time and stable step of the material table for the particles present.
template <Real T>
struct StepLimits {
  T contact_time = std::numeric_limits<T>::infinity();  ///< t_c (Hooke) or T_R (Hertz)
  T stable_step = std::numeric_limits<T>::infinity();   ///< Δt above this is refused
  T advised_step = std::numeric_limits<T>::infinity();  ///< Δt above this warns
  std::string rule;        ///< how advised_step follows from contact_time, e.g. "t_c/20"
  std::string resolution;  ///< what a larger step loses, e.g. "20 steps"
  std::string where;       ///< which pair sets the limit
};

/// The limits of the pair with the shortest contact time.
template <class Law, Real T, int D>
StepLimits<T> step_limits(const PairTable<Law, T>& table, const Particles<T, D>& particles,
                          const std::vector<Wall<T, D>>& walls) {
  StepLimits<T> lim;
  const int nm = table.size();
  std::vector<T> mmin(std::size_t(nm), std::numeric_limits<T>::infinity());
  std::vector<T> rmin(std::size_t(nm), std::numeric_limits<T>::infinity());
  for (index_t i = 0; i < particles.size(); ++i) {
    const auto a = std::size_t(particles.material[std::size_t(i)]);
    mmin[a] = std::min(mmin[a], particles.mass[std::size_t(i)]);
    rmin[a] = std::min(rmin[a], particles.radius[std::size_t(i)]);
  }
  std::vector<char> wall_mat(std::size_t(nm), 0);
  for (const auto& w : walls) wall_mat[std::size_t(w.material)] = 1;
  for (int a = 0; a < nm; ++a) {
    const auto sa = std::size_t(a);
    if (!std::isfinite(mmin[sa])) continue;
    for (int b = 0; b < nm; ++b) {
      const auto sb = std::size_t(b);
      const bool wall = wall_mat[sb] != 0;
      const bool part = std::isfinite(mmin[sb]);
      if (!wall && !part) continue;
      StepScale<T> sc;
      sc.m_eff = mmin[sa];  // against a wall
      sc.r_eff = rmin[sa];
      if (part) {
        const T pair_m = mmin[sa] * mmin[sb] / (mmin[sa] + mmin[sb]);
        sc.m_eff = wall ? std::min(sc.m_eff, pair_m) : pair_m;
        const T pair_r = rmin[sa] * rmin[sb] / (rmin[sa] + rmin[sb]);
        sc.r_eff = wall ? std::min(sc.r_eff, pair_r) : pair_r;
      }
      sc.density = table.material(a).density;
      sc.radius = rmin[sa];
      auto l = Law::step_limit(table.pair(a, b), table.material(a), sc);
      if (l.contact_time < lim.contact_time) {
        lim.contact_time = l.contact_time;
        lim.stable_step = l.stable_step;
        lim.advised_step = l.advised_step;
        lim.rule = std::move(l.rule), lim.resolution = std::move(l.resolution);
        lim.where = message("materials ", a, "-", b, " (", l.detail, ")");
      }
    }
  }
  return lim;
}

/// Refuses Δt above the stable limit; warns above the advised step (settings.warn_small_step).
template <Real T>
void check_time_step(T dt, const StepLimits<T>& lim, const Settings<T>& settings) {
  require(dt > 0 && std::isfinite(dt), "time step dt = ", dt, " must be finite and > 0");
  require(dt <= lim.stable_step, "time step dt = ", dt, " exceeds the stable limit ",
          lim.stable_step, " set by ", lim.where, "; allowed range (0, ", lim.stable_step, "]");
  if (settings.warn_small_step && dt > lim.advised_step) {
    warn(message("time step dt = ", dt, " is above ", lim.rule, " = ", lim.advised_step, " (",
                 lim.where, "); contacts are resolved by fewer than ", lim.resolution));
  }
}

}  // namespace lbdem::dem
