#pragma once
// The granular column collapse scene (docs/design.md §8): a column of width L_i and height H_i held
// behind a gate at x = L_i against the back wall x = 0, on a floor, in a tank of length
// `tank_length`; 2D disks, or 3D spheres in a slab periodic across its width (axis y). The
// vertical axis is the last one. The column is made by depositing a jittered lattice under
// gravity (with `packing_friction`: 0 gives a dense packing, high values a loose one), trimming
// it to H_i, and switching to the flow friction; then the gate is removed at once or lifted.
// Options: a rough base (a row, in 3D a square layer, of fixed grains of diameter d on the floor
// over the whole tank; H_i and the deposit height count from its top), and in 3D frictional side
// walls at y = 0 and y = W instead of the periodic slab (a quasi-2D channel).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/packing.hpp"
#include "lbdem/dem/system.hpp"

namespace lbdem::dem {

template <Real T>
struct ColumnCollapse {
  T diameter = T(3e-3);       ///< mean grain diameter (m); paper: 2 × 0.15 cm
  T polydispersity = T(0.1);  ///< radii uniform in r (1 ± p)
  T density = T(2500);        ///< grain density (kg/m³)
  T column_length = T(0.09);  ///< L_i (m)
  T aspect_ratio = T(1.33);   ///< A = H_i / L_i
  T tank_length = T(0.38);    ///< tank length (m)
  T slab_width = T(4);        ///< 3D: slab width in mean diameters (periodic unless side_walls)
  bool side_walls = false;    ///< 3D: frictional walls at y = 0 and y = W (quasi-2D channel)
  bool rough_base = false;    ///< a layer of fixed grains of diameter d on the floor
  T friction = T(0.28);       ///< grain–grain and grain–wall sliding friction in the flow
  T rolling_friction = T(0);  ///< SDS rolling friction μ_r (read by laws with SDSRolling)
  T packing_friction = T(0);  ///< friction while the column is deposited (0: dense)
  T restitution = T(0.5);
  T stiffness = T(0);    ///< Hooke k_n; 0: from `overlap` below
  T overlap = T(0.005);  ///< static overlap / d at the column base that sets k_n
  T gravity = T(9.81);
  T gate_speed = T(0);          ///< 0: gate removed at once; > 0: lifted at this speed (m/s)
  T steps_per_contact = T(25);  ///< Δt = t_c / steps_per_contact
  T settle_ke = T(1e-8);        ///< deposition ends when KE / (N m g d) falls below this
  unsigned seed = 1;

  [[nodiscard]] T column_height() const { return aspect_ratio * column_length; }
  /// Height of the surface the column stands on: the top of the rough base, or the floor.
  [[nodiscard]] T base_level() const { return rough_base ? diameter : T(0); }
  /// Lattice spacing of the deposition fill.
  [[nodiscard]] T fill_spacing() const { return diameter * (1 + polydispersity) * T(1.02); }
  /// 3D slab width actually used: a whole number (≥ 2) of fill spacings near slab_width d, so
  /// that the fill is uniform across the periodic boundary.
  [[nodiscard]] T slab_length() const {
    return std::max(T(2), std::round(slab_width * diameter / fill_spacing())) * fill_spacing();
  }
  void validate() const {
    require(diameter > 0, "column collapse: diameter = ", diameter, " must be > 0");
    require(polydispersity >= 0 && polydispersity < T(0.5),
            "column collapse: polydispersity = ", polydispersity, " must be in [0, 0.5)");
    require(column_length >= 3 * diameter, "column collapse: column length = ", column_length,
            " must be at least 3 diameters (", 3 * diameter, ")");
    require(aspect_ratio > 0, "column collapse: aspect ratio = ", aspect_ratio, " must be > 0");
    require(tank_length > column_length, "column collapse: tank length = ", tank_length,
            " must exceed the column length ", column_length);
    require(slab_width >= 2, "column collapse: slab width = ", slab_width,
            " diameters must be >= 2 (periodic minimum image)");
    require(friction >= 0 && packing_friction >= 0 && rolling_friction >= 0,
            "column collapse: friction, packing friction and rolling friction must be >= 0");
    require(gate_speed >= 0, "column collapse: gate speed = ", gate_speed, " must be >= 0");
    require(overlap > 0 && overlap < T(0.1), "column collapse: overlap = ", overlap,
            " must be in (0, 0.1)");
    require(steps_per_contact >= 5, "column collapse: steps per contact = ", steps_per_contact,
            " must be >= 5");
  }
  /// Hooke stiffness giving `overlap` × d under the column's weight at its base.
  [[nodiscard]] T normal_stiffness(int dim) const {
    if (stiffness > 0) return stiffness;
    const T base_force =
        density * gravity * column_height() * (dim == 3 ? diameter * diameter : diameter);
    return base_force / (overlap * diameter);
  }
};

/// Domain for the scene: x the tank, (3D: y the periodic slab), vertical last, 1.5 H_i + margin.
template <Real T, int D>
Domain<T, D> collapse_domain(const ColumnCollapse<T>& c) {
  Domain<T, D> d;
  d.lo = Vec<T, D>::Zero();
  d.hi = Vec<T, D>::Zero();
  d.hi[0] = c.tank_length;
  if constexpr (D == 3) d.hi[1] = c.slab_length(), d.periodic[1] = !c.side_walls;
  d.hi[D - 1] = c.base_level() + 2 * c.column_height() + 10 * c.diameter;
  return d;
}

/// Ids of the walls of the scene.
struct CollapseWalls {
  int floor = -1, back = -1, gate = -1, end = -1, side_lo = -1, side_hi = -1;
  int material = -1;
};

/// The rough base: fixed grains of diameter d touching the floor, a row along x (3D: a square
/// layer), as many as fit under the column and, separately, between the gate and the end wall
/// (the gate plane passes between two of them): n = ⌊length / 1.0001 d⌋ grains spread evenly,
/// so the gaps are below length/n − d (0.11 d under a 10 d column, 1 % beyond it) and no grain of
/// the column (≥ 0.9 d across) passes between them. Returns the number added.
template <class Sys>
index_t add_rough_base(Sys& s, const ColumnCollapse<typename Sys::T>& c, int material) {
  using T = typename Sys::T;
  constexpr int D = Sys::D;
  using V = Vec<T, D>;
  const T d = c.diameter;
  index_t ny = 1;
  T sy = 0;
  if constexpr (D == 3) {
    ny = index_t(std::floor(s.domain().hi[1] / (d * T(1.0001))));
    sy = s.domain().hi[1] / T(ny);
  }
  const index_t first = s.particles.size();
  for (const auto& [x0, x1] :
       {std::pair{T(0), c.column_length}, std::pair{c.column_length, c.tank_length}}) {
    const auto nx = index_t(std::floor((x1 - x0) / (d * T(1.0001))));
    const T sx = (x1 - x0) / T(nx);
    for (index_t j = 0; j < ny; ++j) {
      for (index_t i = 0; i < nx; ++i) {
        V x = V::Zero();
        x[0] = x0 + (T(i) + T(0.5)) * sx;
        if constexpr (D == 3) x[1] = (T(j) + T(0.5)) * sy;
        x[D - 1] = d / 2;
        s.particles.fix(s.add_particle(x, V::Zero(), d / 2, material));
      }
    }
  }
  return s.particles.size() - first;
}

/// Settles the lattice fill under gravity. Under full gravity from the first step, a stack that
/// falls onto a rough base, or a wide spread of sizes that falls into gaps, can overlap a pair by
/// more than the overlap guard allows for an instant: the weight above arrives at once on a k_n
/// set for 0.5 % static overlap. Then the fill starts again from the lattice with gravity ramped
/// up over 10 √(d/g), which slows the first impacts about twofold. Fills that settle without
/// tripping the guard are left exactly as they were, so existing packings do not change.
template <class Sys>
void deposit(Sys& s, const ColumnCollapse<typename Sys::T>& c, typename Sys::T dt,
             typename Sys::T ke_per_particle) {
  using T = typename Sys::T;
  constexpr long max_steps = 2'000'000;
  const Sys fill = s;
  try {
    settle(s, dt, ke_per_particle, max_steps);
    return;
  } catch (const StabilityError& e) {
    if (!stopped_on_overlap(e)) throw;
    warn(message("column collapse: the deposition stopped on the overlap guard (", e.what(),
                 "); depositing again with gravity ramped up"));
  }
  s = fill;
  const auto g = s.gravity;
  const T ramp = T(10) * std::sqrt(c.diameter / c.gravity);
  constexpr int stages = 50;
  const long per_stage = std::max<long>(1, std::lround(double(ramp / dt) / stages));
  try {
    for (int k = 1; k <= stages; ++k) {
      s.gravity = g * (T(k) / T(stages));
      s.run(dt, per_stage);
    }
    settle(s, dt, ke_per_particle, max_steps);
  } catch (const StabilityError& e) {
    if (!stopped_on_overlap(e)) throw;
    throw StabilityError(e.step(), e.place(),
                         e.cause() + "; also with gravity ramped up over " + std::to_string(ramp) +
                             " s: stiffer contacts (a smaller overlap) or a narrower size spread "
                             "would deposit this fill");
  }
}

/// Builds, deposits and trims the column; leaves the gate in place. Returns the wall ids.
template <class Sys>
CollapseWalls build_column(Sys& s, const ColumnCollapse<typename Sys::T>& c) {
  using T = typename Sys::T;
  constexpr int D = Sys::D;
  using V = Vec<T, D>;
  c.validate();
  Material<T> m;
  m.density = c.density, m.stiffness = c.normal_stiffness(D), m.restitution = c.restitution;
  m.friction = c.packing_friction;
  m.tangential_damping_ratio = T(1);
  m.rolling_friction = c.rolling_friction, m.rolling_stiffness_ratio = T(0.5);
  m.rolling_damping_ratio = T(1);
  CollapseWalls w;
  w.material = s.add_material(m);
  auto plane = [&](const V& p, const V& n) {
    Wall<T, D> wl;
    wl.point = p, wl.normal = n, wl.material = w.material;
    return s.add_wall(wl);
  };
  w.floor = plane(V::Zero(), V::Unit(D - 1));
  w.back = plane(V::Zero(), V::Unit(0));
  w.gate = plane(c.column_length * V::Unit(0), -V::Unit(0));
  w.end = plane(c.tank_length * V::Unit(0), -V::Unit(0));
  if constexpr (D == 3) {
    if (c.side_walls) {
      w.side_lo = plane(V::Zero(), V::Unit(1));
      w.side_hi = plane(s.domain().hi[1] * V::Unit(1), -V::Unit(1));
    }
  }
  s.gravity = -c.gravity * V::Unit(D - 1);
  const T base = c.base_level();
  if (c.rough_base) add_rough_base(s, c, w.material);
  const index_t n_base = s.particles.size();
  // Lattice with enough rows for H_i after compaction (lattice ≈ 0.6 (2D) / 0.45 (3D) packed).
  LatticeFill<T, D> f;
  f.lo = V::Zero();
  f.lo[D - 1] = base;
  f.hi = V::Zero();
  f.hi[0] = c.column_length;
  if constexpr (D == 3) f.hi[1] = c.slab_length() * (1 + T(1e-9));
  f.hi[D - 1] = base + c.column_height() * (D == 2 ? T(1.45) : T(1.7)) + 2 * c.diameter;
  f.radius = c.diameter / 2, f.polydispersity = c.polydispersity, f.spacing = T(1.02);
  f.jitter = T(0.5), f.seed = c.seed, f.material = w.material;
  fill_lattice(s, f);
  require(s.domain().hi[D - 1] > f.hi[D - 1], "column collapse: domain too low for the fill");
  const T dt = s.step_limits().contact_time / c.steps_per_contact;
  T mgd = 0;
  for (index_t i = n_base; i < s.particles.size(); ++i)  // the column's grains: KE < settle_ke mgd
    mgd += s.particles.mass[std::size_t(i)] * c.gravity * c.diameter;
  deposit(s, c, dt, c.settle_ke * mgd / T(s.particles.size()));
  // trim to H_i (grains reaching above H_i go) and switch to the flow friction
  const T h = base + c.column_height();
  s.remove_particles_if([&](index_t i) {
    return i >= n_base &&
           s.particles.x[std::size_t(D - 1)][std::size_t(i)] + s.particles.radius[std::size_t(i)] >
               h;
  });
  m.friction = c.friction;
  s.set_pair(w.material, w.material, m);
  s.initialize();
  return w;
}

/// Opens the gate: removed at once, or lifted at gate_speed (its bottom edge rises).
template <class Sys>
void open_gate(Sys& s, const CollapseWalls& w, const ColumnCollapse<typename Sys::T>& c) {
  constexpr int D = Sys::D;
  using V = Vec<typename Sys::T, D>;
  if (c.gate_speed <= 0) {
    s.remove_wall(w.gate);
  } else {
    auto& g = s.wall(w.gate);
    g.edge = V::Unit(D - 1);
    g.velocity = c.gate_speed * V::Unit(D - 1);
  }
}

/// Runs the collapse until the front has moved less than `still` × d over `window` seconds
/// (after at least `min_time`), or for max_time. Calls observe(t) every `every` seconds of flow.
template <class Sys, class Observe>
long run_until_deposited(Sys& s, const ColumnCollapse<typename Sys::T>& c, double dt,
                         double max_time, double every, Observe&& observe, double window = 0.3,
                         double still = 0.05, double min_time = 0.2);

/// Front position and deposit height. The front is the largest x reached by grains that form a
/// connected deposit from the back wall (gaps along x under 2 d between consecutive grains),
/// so that isolated bouncing grains do not count; the height is the highest grain top above
/// `base`. Fixed grains (a rough base) are not part of the deposit.
template <class Sys>
std::pair<double, double> front_and_height(const Sys& s, double diameter, double base = 0) {
  constexpr int D = Sys::D;
  const auto n = std::size_t(s.particles.size());
  std::vector<double> xs;
  xs.reserve(n);
  double top = base;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.particles.fixed(index_t(i))) continue;
    xs.push_back(double(s.particles.x[0][i] + s.particles.radius[i]));
    top = std::max(top, double(s.particles.x[std::size_t(D - 1)][i] + s.particles.radius[i]));
  }
  std::sort(xs.begin(), xs.end());
  double front = xs.empty() ? 0 : xs[0];
  for (std::size_t i = 1; i < xs.size(); ++i) {
    if (xs[i] - xs[i - 1] > 2 * diameter) break;
    front = xs[i];
  }
  return {front, top - base};
}
/// The same for the scene: the height counts from its base level.
template <class Sys>
std::pair<double, double> front_and_height(const Sys& s, const ColumnCollapse<typename Sys::T>& c) {
  return front_and_height(s, double(c.diameter), double(c.base_level()));
}

template <class Sys, class Observe>
long run_until_deposited(Sys& s, const ColumnCollapse<typename Sys::T>& c, double dt,
                         double max_time, double every, Observe&& observe, double window,
                         double still, double min_time) {
  const double t0 = double(s.time());
  double next = 0, last_front = -1, last_check = 0;
  long steps = 0;
  for (;;) {
    const double t = double(s.time()) - t0;
    if (t >= next) observe(t), next += every;
    if (t >= max_time) break;
    if (t >= last_check + window) {
      const double f = front_and_height(s, c).first;
      if (t >= min_time && std::abs(f - last_front) < still * double(c.diameter)) break;
      last_front = f, last_check = t;
    }
    s.step(typename Sys::T(dt));
    ++steps;
  }
  return steps;
}

}  // namespace lbdem::dem
