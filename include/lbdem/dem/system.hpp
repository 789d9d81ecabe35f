#pragma once
// A DEM system: particles, materials, walls, neighbour list and the velocity-Verlet integrator.
//
// One step (Δt):  v += Δt/2 F/m, ω += Δt/2 M/I;  x += Δt v;  walls move;  rebuild the Verlet list
// if a particle moved more than skin/2;  forces;  v += Δt/2 F/m, ω += Δt/2 M/I  [; with a
// shadow-corrected integrator (integrator.hpp), one energy-defect impulse per contact].
// The force on particle i is  (m_i − ρ_f V_i) g + f_ext_i + Σ contacts;  the torque
// t_ext_i + Σ contacts. A coupling writes f_ext / t_ext (hydrodynamic load) and calls step(dt)
// n times with them held fixed; set fluid_density to add buoyancy −ρ_f V g.
//
// One thread: a single pass over the half list drifts each particle shortly before the first
// row that needs it, adds each pair force to both bodies (Newton's third law) and finishes
// particle i (walls, half kick) as soon as row i is done, so each particle is brought into cache
// about once per step. Several threads: the same sweep on one block of rows per thread, the
// pairs that cross into a later block computed first into per-pair slots; or, when the list's
// index bandwidth is too large for blocks, pair forces into slots and a gather through the
// list and its transpose. All three sum each particle's forces in the same order, so results
// do not depend on the thread count (bit for bit).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "lbdem/core/error.hpp"
#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_history.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/contact_view.hpp"
#include "lbdem/dem/domain.hpp"
#include "lbdem/dem/integrator.hpp"
#include "lbdem/dem/material.hpp"
#include "lbdem/dem/neighbor_list.hpp"
#include "lbdem/dem/pair_table.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/dem/time_step.hpp"
#include "lbdem/dem/wall.hpp"

namespace lbdem::dem {

/// A DEM model: real type, dimension (2: disks, 3: spheres), contact law and time integration
/// (integrator.hpp: VelocityVerlet, or ShadowCorrectedVerlet for energy-exact elastic gases).
template <Real T, int D, class Law, class Integrator = VelocityVerlet>
struct Model {
  using real = T;
  static constexpr int dim = D;
  using contact_law = Law;
  using integrator = Integrator;
};

template <class M>
concept DemModel = requires {
  typename M::real;
  typename M::contact_law;
  { M::dim } -> std::convertible_to<int>;
}
&&Real<typename M::real> && (M::dim == 2 || M::dim == 3);

/// Run-time checks and tolerances.
template <Real T>
struct Settings {
  T skin = T(-1);               ///< Verlet skin; negative: 0.2 × the largest radius
  long check_interval = 100;    ///< steps between state checks (0: never)
  T max_overlap = T(0.1);       ///< run-time limit of δ / min(R_i, R_j)
  T start_overlap = T(1e-3);    ///< allowed δ / min(R_i, R_j) in the initial state
  bool warn_small_step = true;  ///< warn when Δt > t_c / 20
};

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

/// The start of the cause of a run stopped by the overlap guard (System::settings.max_overlap).
inline constexpr std::string_view overlap_guard_cause = "overlap / radius = ";

/// Whether a StabilityError is the overlap guard's, rather than a non-finite state or a particle
/// leaving the domain.
inline bool stopped_on_overlap(const StabilityError& e) {
  return e.cause().starts_with(overlap_guard_cause);
}

template <class M>
class System {
  static_assert(DemModel<M>,
                "lbdem::dem::System<M>: M must be a DEM model with `real` (float or double), "
                "`dim` (2 or 3) and `contact_law`, e.g. dem::Model<double, 3, dem::paper_law>");

 public:
  using T = typename M::real;
  static constexpr int D = M::dim;
  using Law = typename M::contact_law;
  using Integrator = integrator_of<M>;
  using vec = Vec<T, D>;
  using ang = Ang<T, D>;
  using History = ContactHistories<Law, T, D>;

  static_assert(IntegratorPolicy<Integrator>,
                "lbdem::dem::System<M>: M::integrator must be an integration policy with "
                "shadow_correction, every_contact_step and name, e.g. dem::VelocityVerlet or "
                "dem::ShadowCorrectedVerlet");
  static constexpr bool shadow_ = Integrator::shadow_correction;
  static_assert(!shadow_ || std::same_as<typename Law::damping, NoDamping>,
                "lbdem::dem::ShadowCorrectedVerlet / ShadowOnsetVerlet correct the energy of "
                "elastic contacts: the damping slot must be NoDamping (with a dashpot the energy "
                "is not conserved anyway; use dem::VelocityVerlet)");
  static_assert(!shadow_ || Integrator::every_contact_step || Law::normal::exponent == 1,
                "lbdem::dem::ShadowOnsetVerlet removes a linear spring's kink at onset and exit; "
                "a Hertz contact's energy error is spread over the whole contact: use "
                "dem::ShadowCorrectedVerlet");

  Particles<T, D> particles;
  vec gravity = vec::Zero();
  T fluid_density = T(0);  ///< buoyancy: gravity acts on (m − ρ_f V)
  Settings<T> settings;

  explicit System(const Domain<T, D>& domain) : domain_(domain) { domain_.validate(); }

  // ------------------------------------------------------------------ set-up
  /// The law's own material: density and one parameter block per slot.
  using material_type = MaterialOf<Law, T>;
  /// Adds a material and returns its id: a flat dem::Material (read by every built-in slot) or
  /// the law's material_type.
  int add_material(const Material<T>& m) { return materials_.add(m); }
  int add_material(const material_type& m) { return materials_.add(m); }
  /// Replaces the mixed parameters of pair (a, b) by those of `m` paired with itself.
  void set_pair(int a, int b, const Material<T>& m) { materials_.set_pair(a, b, m); }
  void set_pair(int a, int b, const material_type& m) { materials_.set_pair(a, b, m); }
  [[nodiscard]] const PairTable<Law, T>& materials() const { return materials_; }

  /// Adds a particle with mass from the material density.
  index_t add_particle(const vec& x, const vec& v, T radius, int material) {
    materials_.check_id(material);
    require(radius > 0 && std::isfinite(radius), "particle ", particles.size(),
            ": radius = ", radius, " must be finite and > 0");
    return add_particle(x, v, radius, material,
                        materials_.material(material).density * body_volume<D>(radius));
  }
  /// Adds a particle of explicit mass.
  index_t add_particle(const vec& x, const vec& v, T radius, int material, T mass) {
    materials_.check_id(material);
    ready_ = false;
    return particles.add(x, v, radius, mass, material);
  }

  /// Removes every particle i with pred(i) true (e.g. trimming a settled column to its height).
  /// Indices of the others shift down; contact histories are dropped and the list is rebuilt
  /// at the next step. Returns the number removed.
  template <class Pred>
  index_t remove_particles_if(Pred&& pred) {
    const index_t n = particles.size();
    std::vector<char> keep(std::size_t(n), 1);
    index_t removed = 0;
    for (index_t i = 0; i < n; ++i)
      if (pred(i)) keep[std::size_t(i)] = 0, ++removed;
    if (removed == 0) return 0;
    particles.compact(keep);
    list_ = NeighborList<T, D>{};
    hist_.clear(), pair_force_.clear(), touching_.clear();
    shadow_events_.clear();
    ready_ = false;
    return removed;
  }

  int add_wall(Wall<T, D> w) {
    materials_.check_id(w.material);
    w.normalize(int(walls_.size()));
    walls_.push_back(w);
    ready_ = false;
    return int(walls_.size()) - 1;
  }
  /// Walls on the 2D faces of [lo, hi] with inward normals (order −x, +x, −y, +y[, −z, +z]);
  /// returns the id of the first.
  int add_box(const vec& lo, const vec& hi, int material) {
    const int first = int(walls_.size());
    for (int d = 0; d < D; ++d) {
      Wall<T, D> a, b;
      a.point = lo, a.normal = vec::Unit(d), a.material = material;
      b.point = hi, b.normal = -vec::Unit(d), b.material = material;
      add_wall(a), add_wall(b);
    }
    return first;
  }
  [[nodiscard]] Wall<T, D>& wall(int w) { return walls_.at(std::size_t(w)); }
  [[nodiscard]] const Wall<T, D>& wall(int w) const { return walls_.at(std::size_t(w)); }
  [[nodiscard]] int wall_count() const { return int(walls_.size()); }
  /// Removes a wall at once (a gate opened suddenly); its contacts end this step.
  void remove_wall(int w) { wall(w).active = false; }

  [[nodiscard]] const Domain<T, D>& domain() const { return domain_; }
  [[nodiscard]] long step_count() const { return step_; }
  [[nodiscard]] T time() const { return time_; }
  [[nodiscard]] const NeighborList<T, D>& neighbors() const { return list_; }

  // ------------------------------------------------------------------ time stepping
  /// Validates the initial state, builds the neighbour list and computes the first forces.
  /// Called by the first step(); call it again after adding particles or walls mid-run (the
  /// start-overlap check applies only before the first step).
  void initialize() {
    const index_t n = particles.size();
    for (index_t i = 0; i < n; ++i) {
      const vec x = particles.position(i);
      if (!domain_.inside(x)) {
        throw InputError(message("lbdem: particle ", i, " at ", format_vec(x),
                                 " is outside the domain ", format_vec(domain_.lo), " – ",
                                 format_vec(domain_.hi), " on a non-periodic axis"));
      }
    }
    skin_ = settings.skin;
    if (skin_ < 0) {
      T rmax = 0;
      for (const T r : particles.radius) rmax = std::max(rmax, r);
      skin_ = T(0.2) * rmax;
    }
    const std::size_t nw = walls_.size();
    wall_force_.assign(std::size_t(n) * nw, vec::Zero());
    wall_touching_.assign(std::size_t(n) * nw, 0);
    wall_hist_.assign(std::size_t(n) * nw);
    rebuild();
    if (step_ == 0) check_start_overlaps();
    reset_forces();
    compute_forces(T(0), T(0), false);
    ready_ = true;
    checked_dt_ = T(-1);
  }

  /// Advances by one velocity-Verlet step.
  void step(T dt) {
    if (!ready_) initialize();
    if (dt != checked_dt_) check_time_step(dt);
    const T h = T(0.5) * dt;
    if (serial_forces()) {
      // A read-only pass decides whether this step's drift takes a particle beyond skin/2 of
      // its position at the last list build; if not, one pass drifts and computes the forces.
      const bool moved_far = moves_beyond_skin(h, dt);
      for (auto& w : walls_) w.point += dt * w.velocity;
      if (moved_far) {
        kick_drift(h, dt, 0, particles.size());
        rebuild();
      }
      compute_forces(dt, h, !moved_far);
    } else {
      // the drift pass measures the displacements (the same expression as moves_beyond_skin)
      const bool moved_far = kick_drift(h, dt, 0, particles.size()) > T(0.25) * skin_ * skin_;
      for (auto& w : walls_) w.point += dt * w.velocity;
      if (moved_far) rebuild();
      compute_forces(dt, h, false);
    }
    if constexpr (shadow_) apply_shadow_events();
    ++step_;
    time_ += dt;
    if (settings.check_interval > 0 && step_ % settings.check_interval == 0) check_state();
  }
  void run(T dt, long steps) {
    for (long s = 0; s < steps; ++s) step(dt);
  }

  // ------------------------------------------------------------------ guards
  /// Contact time and stable step over the material pairs present (particles and walls).
  [[nodiscard]] StepLimits<T> step_limits() const {
    StepLimits<T> lim;
    const int nm = materials_.size();
    std::vector<T> mmin(std::size_t(nm), std::numeric_limits<T>::infinity());
    std::vector<T> rmin(std::size_t(nm), std::numeric_limits<T>::infinity());
    for (index_t i = 0; i < particles.size(); ++i) {
      const auto a = std::size_t(particles.material[std::size_t(i)]);
      mmin[a] = std::min(mmin[a], particles.mass[std::size_t(i)]);
      rmin[a] = std::min(rmin[a], particles.radius[std::size_t(i)]);
    }
    std::vector<char> wall_mat(std::size_t(nm), 0);
    for (const auto& w : walls_) wall_mat[std::size_t(w.material)] = 1;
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
        sc.density = materials_.material(a).density;
        sc.radius = rmin[sa];
        auto l = Law::step_limit(materials_.pair(a, b), materials_.material(a), sc);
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

  /// Refuses Δt above the stable limit; warns above the normal slot's advised step (t_c/20 for
  /// Hooke, T_R/5 for Hertz).
  void check_time_step(T dt) {
    require(dt > 0 && std::isfinite(dt), "time step dt = ", dt, " must be finite and > 0");
    const auto lim = step_limits();
    require(dt <= lim.stable_step, "time step dt = ", dt, " exceeds the stable limit ",
            lim.stable_step, " set by ", lim.where, "; allowed range (0, ", lim.stable_step, "]");
    if (settings.warn_small_step && dt > lim.advised_step) {
      warn(message("time step dt = ", dt, " is above ", lim.rule, " = ", lim.advised_step, " (",
                   lim.where, "); contacts are resolved by fewer than ", lim.resolution));
    }
    checked_dt_ = dt;
  }

  /// Stops the run (StabilityError) on a non-finite state, a particle outside a bounded axis of
  /// the domain, or an overlap above settings.max_overlap.
  void check_state() const {
    const index_t n = particles.size();
    for (index_t i = 0; i < n; ++i) {
      const vec x = particles.position(i);
      if (!x.allFinite() || !particles.velocity(i).allFinite() || !particles.omega(i).allFinite())
        throw StabilityError(step_, message("particle ", i),
                             "non-finite position, velocity or spin");
      if (!domain_.inside(x))
        throw StabilityError(
            step_, message("particle ", i, " at ", format_vec(x)),
            message("left the domain ", format_vec(domain_.lo), " – ", format_vec(domain_.hi)));
    }
    for (index_t i = 0; i < n; ++i) {
      for (index_t k = list_.start[std::size_t(i)]; k < list_.start[std::size_t(i + 1)]; ++k) {
        const index_t j = list_.partner[std::size_t(k)];
        const T ratio = overlap(i, j) / std::min(radius(i), radius(j));
        if (ratio > settings.max_overlap)
          throw StabilityError(step_, message("particles ", i, " and ", j),
                               message(overlap_guard_cause, ratio, " above the limit ",
                                       settings.max_overlap, " (time step too large or too soft)"));
      }
    }
  }

  // ------------------------------------------------------------------ diagnostics
  [[nodiscard]] T kinetic_energy() const {
    T e = 0;
    for (index_t i = 0; i < particles.size(); ++i) {
      const auto s = std::size_t(i);
      e += T(0.5) * particles.mass[s] * particles.velocity(i).squaredNorm() +
           T(0.5) * particles.inertia[s] * particles.omega(i).squaredNorm();
    }
    return e;
  }
  /// Elastic energy stored in the normal springs (tangential springs not included).
  [[nodiscard]] T elastic_energy() const {
    T e = 0;
    for_each_contact([&](const ContactRecord<T, D>& c) {
      const int mi = particles.material[std::size_t(c.i)];
      const int mj =
          c.wall >= 0 ? walls_[std::size_t(c.wall)].material : particles.material[std::size_t(c.j)];
      const T ri = radius(c.i);
      const T reff = c.wall >= 0 ? ri : ri * radius(c.j) / (ri + radius(c.j));
      e += Law::normal::energy(materials_.pair(mi, mj).normal, c.overlap, reff);
    });
    return e;
  }
  /// Potential energy in gravity, −Σ (m − ρ_f V) g·x.
  [[nodiscard]] T potential_energy() const {
    T e = 0;
    for (index_t i = 0; i < particles.size(); ++i)
      e -= effective_mass(i) * gravity.dot(particles.position(i));
    return e;
  }
  /// Total force exerted by the particles on wall w (minus the sum of its contact forces).
  [[nodiscard]] vec wall_force(int w) const {
    vec f = vec::Zero();
    const std::size_t nw = walls_.size();
    for (index_t i = 0; i < particles.size(); ++i)
      f -= wall_force_[std::size_t(i) * nw + std::size_t(w)];
    return f;
  }
  [[nodiscard]] index_t contact_count() const {
    index_t c = 0;
    for_each_contact([&](const ContactRecord<T, D>&) { ++c; });
    return c;
  }
  /// Calls f(ContactRecord) for every active contact (pairs first, then walls).
  template <class F>
  void for_each_contact(F&& f) const {
    const index_t n = particles.size();
    if (!ready_ && n > 0) return;
    ContactRecord<T, D> r;
    for (index_t i = 0; i < n; ++i) {
      for (index_t k = list_.start[std::size_t(i)]; k < list_.start[std::size_t(i + 1)]; ++k) {
        const index_t j = list_.partner[std::size_t(k)];
        const vec dx = separation(i, j);
        const T dist = dx.norm(), rs = radius(i) + radius(j);
        if (dist >= rs) continue;
        r.i = i, r.j = j, r.wall = -1, r.overlap = rs - dist;
        r.normal = dx / dist;
        const vec fk = pair_force_[std::size_t(k)];
        r.f_normal = fk.dot(r.normal) * r.normal;
        r.f_tangential = fk - r.f_normal;
        r.branch_i = -(radius(i) - r.overlap / 2) * r.normal;
        r.point = particles.position(i) + r.branch_i;
        r.branch_j = r.branch_i + dx;
        f(r);
      }
    }
    const std::size_t nw = walls_.size();
    for (index_t i = 0; i < n; ++i) {
      for (std::size_t w = 0; w < nw; ++w) {
        const vec fw = wall_force_[std::size_t(i) * nw + w];
        const auto& wl = walls_[w];
        const T dist = (particles.position(i) - wl.point).dot(wl.normal);
        const T delta = radius(i) - dist;
        if (!wl.active || delta <= 0 || fw.squaredNorm() == T(0)) continue;
        r.i = i, r.j = -1, r.wall = int(w), r.overlap = delta, r.normal = wl.normal;
        r.f_normal = fw.dot(wl.normal) * wl.normal;
        r.f_tangential = fw - r.f_normal;
        r.branch_i = -dist * wl.normal;
        r.point = particles.position(i) + r.branch_i;
        r.branch_j = vec::Zero();
        f(r);
      }
    }
  }
  void export_contacts(ContactView<T, D>& view) const {
    view.clear();
    for_each_contact([&](const ContactRecord<T, D>& r) { view.push(r); });
  }

  /// Wall-clock seconds spent rebuilding the neighbour list (binning, list, history carry).
  [[nodiscard]] double neighbor_seconds() const { return neighbor_seconds_; }
  /// Current Verlet skin (after initialize()).
  [[nodiscard]] T skin() const { return skin_; }

 private:
  [[nodiscard]] T radius(index_t i) const { return particles.radius[std::size_t(i)]; }
  [[nodiscard]] T effective_mass(index_t i) const {
    return particles.mass[std::size_t(i)] - fluid_density * particles.volume(i);
  }
  [[nodiscard]] vec separation(index_t i, index_t j) const {
    vec dx;
    for (int d = 0; d < D; ++d)
      dx[d] = domain_.image(
          particles.x[std::size_t(d)][std::size_t(i)] - particles.x[std::size_t(d)][std::size_t(j)],
          d);
    return dx;
  }
  [[nodiscard]] T overlap(index_t i, index_t j) const {
    return radius(i) + radius(j) - separation(i, j).norm();
  }

  void check_start_overlaps() const {
    const index_t n = particles.size();
    for (index_t i = 0; i < n; ++i) {
      for (index_t k = list_.start[std::size_t(i)]; k < list_.start[std::size_t(i + 1)]; ++k) {
        const index_t j = list_.partner[std::size_t(k)];
        const T ratio = overlap(i, j) / std::min(radius(i), radius(j));
        require(ratio <= settings.start_overlap, "particles ", i, " and ", j,
                " overlap at the start by ", ratio,
                " of the smaller radius; allowed <= ", settings.start_overlap);
      }
      for (std::size_t w = 0; w < walls_.size(); ++w) {
        const auto& wl = walls_[w];
        if (!wl.active) continue;
        const T dist = (particles.position(i) - wl.point).dot(wl.normal);
        if (dist < -radius(i)) continue;  // behind a one-sided wall: not in contact
        if (wl.bounded() && (particles.position(i) - dist * wl.normal - wl.point).dot(wl.edge) < 0)
          continue;
        const T ratio = (radius(i) - dist) / radius(i);
        require(ratio <= settings.start_overlap, "particle ", i, " overlaps wall ", w,
                " at the start by ", ratio, " of its radius; allowed <= ", settings.start_overlap);
      }
    }
  }

  /// Whether the drift x + Δt (v + h F/m) takes a particle more than skin/2 away from its
  /// position at the last list build.
  [[nodiscard]] bool moves_beyond_skin(T h, T dt) const {
    const index_t n = particles.size();
    const T lim = T(0.25) * skin_ * skin_;
    if (n < parallel_threshold || serial_forces()) return max_drift_sq(h, dt, 0, n) > lim;
    constexpr index_t block = 1024;
    const index_t nb = (n + block - 1) / block;
    T r2max = 0;
#pragma omp parallel for schedule(static) reduction(max : r2max)
    for (index_t k = 0; k < nb; ++k)
      r2max = std::max(r2max, max_drift_sq(h, dt, k * block, std::min(n, (k + 1) * block)));
    return r2max > lim;
  }
  /// Largest squared distance from the list-build position after the drift, over [b, e)
  /// (a plain `omp simd` loop: it vectorizes, unlike a combined `parallel for simd`).
  [[nodiscard]] T max_drift_sq(T h, T dt, index_t b, index_t e) const {
    const auto& p = particles;
    std::array<const T*, D> X, V, F, X0;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      X[sd] = p.x[sd].data(), V[sd] = p.v[sd].data(), F[sd] = p.f[sd].data();
      X0[sd] = x_ref_[sd].data();
    }
    const T* inv_m = p.inv_mass.data();
    T r2max = 0;
    LBDEM_DEM_SIMD(reduction(max : r2max))
    for (index_t i = b; i < e; ++i) {
      const T hm = h * inv_m[i];
      T r2 = 0;
      for (int d = 0; d < D; ++d) {
        const auto sd = std::size_t(d);
        const T x = X[sd][i] + dt * (V[sd][i] + hm * F[sd][i]);
        r2 += (x - X0[sd][i]) * (x - X0[sd][i]);
      }
      r2max = std::max(r2max, r2);
    }
    return r2max;
  }

  /// For particles [b, e): v += h F/m, ω += h M/I, x += Δt v; then F = (m − ρ_f V) g + f_ext,
  /// M = t_ext, the start of the next force sum.
  /// Returns the largest squared distance from the list-build positions after the drift.
  T kick_drift(T h, T dt, index_t b, index_t e) {
    if (e - b < parallel_threshold || serial_forces()) return kick_drift_block<true>(h, dt, b, e);
    constexpr index_t block = 1024;
    const index_t nb = (e - b + block - 1) / block;
    T r2max = 0;
#pragma omp parallel for schedule(static) reduction(max : r2max)
    for (index_t k = 0; k < nb; ++k)
      r2max = std::max(
          r2max, kick_drift_block<true>(h, dt, b + k * block, std::min(e, b + (k + 1) * block)));
    return r2max;
  }
  template <bool Measure>
  T kick_drift_block(T h, T dt, index_t b, index_t e) {
    if (fluid_density == T(0)) return kick_drift<false, Measure>(h, dt, b, e);
    return kick_drift<true, Measure>(h, dt, b, e);
  }
  /// With `Measure`, also returns the largest squared distance from the list-build positions.
  template <bool Buoyant, bool Measure>
  T kick_drift(T h, T dt, index_t b, index_t e) {
    auto& p = particles;
    // Hoisted raw pointers: `omp simd` tells the compiler the arrays do not overlap, so the
    // loop vectorizes without run-time alias checks over its many streams.
    std::array<T*, D> X, V, F;
    std::array<const T*, D> Fe, X0;
    std::array<T*, rot_dim<D>> W, Tq;
    std::array<const T*, rot_dim<D>> Te;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      X[sd] = p.x[sd].data(), V[sd] = p.v[sd].data(), F[sd] = p.f[sd].data();
      Fe[sd] = p.f_ext[sd].data(), X0[sd] = x_ref_[sd].data();
    }
    for (int d = 0; d < rot_dim<D>; ++d) {
      const auto sd = std::size_t(d);
      W[sd] = p.w[sd].data(), Tq[sd] = p.t[sd].data(), Te[sd] = p.t_ext[sd].data();
    }
    const T* inv_m = p.inv_mass.data();
    const T* inv_i = p.inv_inertia.data();
    const T* mass = p.mass.data();
    const T* R = p.radius.data();
    const vec g = gravity;
    const T rho_f = fluid_density;
    T r2max = 0;
    LBDEM_DEM_SIMD(reduction(max : r2max))
    for (index_t i = b; i < e; ++i) {
      const T hm = h * inv_m[i], hi = h * inv_i[i];
      T m_eff = mass[i];
      if constexpr (Buoyant) m_eff -= rho_f * body_volume<D>(R[i]);
      T r2 = 0;
      for (int d = 0; d < D; ++d) {
        const auto sd = std::size_t(d);
        const T v = V[sd][i] + hm * F[sd][i];
        V[sd][i] = v;
        const T x = X[sd][i] + dt * v;
        X[sd][i] = x;
        if constexpr (Measure) r2 += (x - X0[sd][i]) * (x - X0[sd][i]);
        F[sd][i] = m_eff * g[d] + Fe[sd][i];
      }
      for (int d = 0; d < rot_dim<D>; ++d) {
        const auto sd = std::size_t(d);
        W[sd][i] += hi * Tq[sd][i];
        Tq[sd][i] = Te[sd][i];
      }
      r2max = std::max(r2max, r2);
    }
    return r2max;
  }
  /// F = (m − ρ_f V) g + f_ext, M = t_ext (before the first force sum).
  void reset_forces() {
    auto& p = particles;
    for (index_t i = 0; i < p.size(); ++i) {
      const auto si = std::size_t(i);
      T m_eff = p.mass[si];
      if (fluid_density != T(0)) m_eff -= fluid_density * body_volume<D>(p.radius[si]);
      for (int d = 0; d < D; ++d)
        p.f[std::size_t(d)][si] = m_eff * gravity[d] + p.f_ext[std::size_t(d)][si];
      for (int d = 0; d < rot_dim<D>; ++d) p.t[std::size_t(d)][si] = p.t_ext[std::size_t(d)][si];
    }
  }
  void rebuild() {
    const auto clock0 = std::chrono::steady_clock::now();
    const index_t n = particles.size();
    // Wrap periodic axes into the box; the list uses minimum images from here on.
    for (int d = 0; d < D; ++d) {
      if (!domain_.periodic[std::size_t(d)]) continue;
      const T lo = domain_.lo[d], L = domain_.length(d);
      for (T& x : particles.x[std::size_t(d)]) x -= L * std::floor((x - lo) / L);
    }
    for (int d = 0; d < D; ++d) x_ref_[std::size_t(d)] = particles.x[std::size_t(d)];
    list_.build(
        particles, domain_, skin_,
        [&](index_t count) {
          next_touching_.assign(std::size_t(count), 0);
          next_pf_.assign(std::size_t(count), vec::Zero());
          next_hist_.assign(std::size_t(count));
        },
        [&](index_t a, index_t b) {
          next_touching_[std::size_t(b)] = touching_[std::size_t(a)];
          next_pf_[std::size_t(b)] = pair_force_[std::size_t(a)];
          next_hist_.carry(hist_, std::size_t(a), std::size_t(b));
        });
    pair_force_.swap(next_pf_);
    touching_.swap(next_touching_);
    hist_.swap(next_hist_);
    bandwidth_ = 0;
    for (index_t i = 0; i < n; ++i)
      if (list_.start[std::size_t(i + 1)] > list_.start[std::size_t(i)])
        bandwidth_ = std::max(bandwidth_,
                              list_.partner[std::size_t(list_.start[std::size_t(i + 1)] - 1)] - i);
    const auto np = std::size_t(list_.pair_count());
    torque_i_.assign(np, ang::Zero()), torque_j_.assign(np, ang::Zero());
    neighbor_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
  }

  /// Pointers of the force passes, copied into each parallel region: a store through the
  /// uint8_t contact flags may alias anything, and would otherwise force the compiler to reload
  /// every std::vector's data pointer after each flag write.
  struct Arrays {
    std::array<const T*, D> x;
    std::array<T*, D> v, f;
    std::array<T*, rot_dim<D>> w, t;
    std::array<T, D> period, inv_period;  ///< minimum image; 0 on bounded axes (no branch)
    const T *radius, *mass, *inv_m, *inv_i;
    const int* material;
    const index_t *start, *partner, *tstart, *tpair;
    std::uint8_t* touching;
    vec* pf;
    typename History::tangential_type* ht;
    typename History::rolling_type* hr;
    typename History::twisting_type* hw;
    ang *ti, *tj;
  };
  Arrays arrays() {
    auto& p = particles;
    Arrays a;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      a.x[sd] = p.x[sd].data(), a.v[sd] = p.v[sd].data(), a.f[sd] = p.f[sd].data();
      a.period[sd] = domain_.periodic[sd] ? domain_.length(d) : T(0);
      a.inv_period[sd] = domain_.periodic[sd] ? T(1) / domain_.length(d) : T(0);
    }
    for (int d = 0; d < rot_dim<D>; ++d)
      a.w[std::size_t(d)] = p.w[std::size_t(d)].data(),
      a.t[std::size_t(d)] = p.t[std::size_t(d)].data();
    a.radius = p.radius.data(), a.mass = p.mass.data();
    a.inv_m = p.inv_mass.data(), a.inv_i = p.inv_inertia.data(), a.material = p.material.data();
    a.start = list_.start.data(), a.partner = list_.partner.data();
    a.tstart = list_.tstart.data(), a.tpair = list_.tpair.data();
    a.touching = touching_.data(), a.pf = pair_force_.data();
    a.ht = hist_.tangential.data(), a.hr = hist_.rolling.data(), a.hw = hist_.twisting.data();
    a.ti = torque_i_.data(), a.tj = torque_j_.data();
    return a;
  }

  /// Minimum-image separation x_i − x_j of pair k and whether the two bodies touch (the
  /// distance test every listed pair takes each step; kept small so that it inlines).
  static bool pair_touches(const Arrays a, const vec& xi, T ri, std::size_t sj, vec& dx, T& r2) {
    for (int d = 0; d < D; ++d) {
      const T u = xi[d] - a.x[std::size_t(d)][sj];
      dx[d] = u - a.period[std::size_t(d)] * std::nearbyint(u * a.inv_period[std::size_t(d)]);
    }
    r2 = dx.squaredNorm();
    const T rs = ri + a.radius[sj];
    return r2 < rs * rs;
  }
  /// A listed pair that is apart: if it touched at the last step, forget its force and history.
  static void pair_apart(const Arrays a, std::size_t sk) {
    if (!a.touching[sk]) return;
    a.touching[sk] = 0;
    a.pf[sk].setZero();
    a.ti[sk].setZero(), a.tj[sk].setZero();
    clear_history_at(a, sk);
  }

  static void clear_history_at(const Arrays a, std::size_t sk) {
    if constexpr (keeps_history<typename Law::tangential, T, D>) detail::clear_history(a.ht[sk]);
    if constexpr (keeps_history<typename Law::rolling, T, D>) detail::clear_history(a.hr[sk]);
    if constexpr (keeps_history<typename Law::twisting, T, D>) detail::clear_history(a.hw[sk]);
  }

  /// Pair k = (i, j) in contact: its force on i (also stored in pf[k]) and the torques on i, j.
  void pair_contact(const Arrays a, std::size_t si, std::size_t sj, std::size_t sk, const vec& dx,
                    T r2, T dt, vec& fij, ang& tqi, ang& tqj) {
    [[maybe_unused]] bool onset = false;
    if constexpr (shadow_) onset = !a.touching[sk];
    a.touching[sk] = 1;
    const T ri = a.radius[si], rj = a.radius[sj], rs = ri + rj;
    vec vi, vj;
    ang wi, wj;
    for (int d = 0; d < D; ++d) vi[d] = a.v[std::size_t(d)][si], vj[d] = a.v[std::size_t(d)][sj];
    for (int d = 0; d < rot_dim<D>; ++d)
      wi[d] = a.w[std::size_t(d)][si], wj[d] = a.w[std::size_t(d)][sj];
    const T dist = std::sqrt(r2);
    ContactKinematics<T, D> c;
    c.n = dx / dist;
    c.delta = rs - dist;
    // lever arms: the contact point, or the full radii (LeverArm::radius)
    T ai = ri, aj = rj;
    if constexpr (Law::lever_arm == LeverArm::contact_point)
      ai = ri - T(0.5) * c.delta, aj = rj - T(0.5) * c.delta;
    c.r_eff = ri * rj / rs;
    // A fixed body (inverse mass 0) is a wall to its partner: m_eff is the partner's mass.
    const T mi = a.mass[si], mj = a.mass[sj];
    c.m_eff = a.inv_m[si] == T(0) ? mj : a.inv_m[sj] == T(0) ? mi : mi * mj / (mi + mj);
    c.v_rel = vi - vj - cross<T, D>(ang(ai * wi + aj * wj), c.n);
    c.w_rel = wi - wj;
    c.dt = dt;
    const auto& pp = materials_.pair(a.material[si], a.material[sj]);
    const auto res = Law::evaluate(pp, c, detail::history_at(a.ht, sk),
                                   detail::history_at(a.hr, sk), detail::history_at(a.hw, sk));
    if constexpr (shadow_)
      if (Integrator::every_contact_step || onset)
        shadow_pair_event(a, si, sj, dx, pp, c.r_eff, dt);
    fij = res.fn * c.n + res.ft;
    a.pf[sk] = fij;
    const ang tf = cross<T, D>(c.n, res.ft);
    tqi = -ai * tf + res.couple;
    tqj = -aj * tf - res.couple;
  }

  /// Forces and torques of all contacts added to F, M (which hold gravity and the external
  /// load); then v += kick F/m, ω += kick M/I. Each particle sums, in this order: the pairs
  /// where it is the second body (by increasing first body), its own row, its walls; so the
  /// serial and the parallel pass give bit-identical results.
  /// With `drift`, the serial pass also applies kick_drift(kick, dt) to each particle just
  /// before the first row that needs it.
  void compute_forces(T dt, T kick, bool drift) {
    if (serial_forces())
      forces_serial(dt, kick, drift);
    else if (4 * bandwidth_ * thread_count() < particles.size())
      forces_sweep_parallel(dt, kick);
    else
      forces_parallel(dt, kick);
  }

  /// The one-pass sweep on blocks of rows, one block per thread, with the serial sweep's order
  /// of additions: first the pairs that reach into a later block are computed into their slots
  /// (they lie in the last `bandwidth` rows of a block); after a barrier each thread adds, to
  /// the first particles of its block, those slots from earlier blocks (which come first in the
  /// serial order), then sweeps its rows, adding each in-block pair to both bodies and reading
  /// the cross-block pairs of its own rows from their slots.
  void forces_sweep_parallel(T dt, T kick) {
    const Arrays as = arrays();
    const index_t n = particles.size();
#pragma omp parallel
    {
      const Arrays a = as;
#if defined(_OPENMP)
      const index_t nt = omp_get_num_threads(), t = omp_get_thread_num();
#else
      const index_t nt = 1, t = 0;
#endif
      const index_t b = n * t / nt, e = n * (t + 1) / nt;
      // 1. pairs of this block's last rows whose partner lies in a later block
      for (index_t i = std::max(b, e - bandwidth_ - 1); i < e; ++i) {
        const auto si = std::size_t(i);
        vec xi;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si];
        const T ri = a.radius[si];
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
          if (index_t(sj) < e) continue;
          vec dx, fij;
          T r2;
          if (pair_touches(a, xi, ri, sj, dx, r2))
            pair_contact(a, si, sj, sk, dx, r2, dt, fij, a.ti[sk], a.tj[sk]);
          else
            pair_apart(a, sk);
        }
      }
#pragma omp barrier
      // 2. contributions of earlier blocks, in the serial order (by increasing first body)
      const index_t first_own_pair = a.start[std::size_t(b)];
      for (index_t j = b; j < std::min(e, b + bandwidth_ + 1); ++j) {
        const auto sj = std::size_t(j);
        for (index_t q = a.tstart[sj]; q < a.tstart[sj + 1]; ++q) {
          const auto k = std::size_t(a.tpair[std::size_t(q)]);
          if (index_t(k) >= first_own_pair) break;
          if (!a.touching[k]) continue;
          for (int d = 0; d < D; ++d) a.f[std::size_t(d)][sj] -= a.pf[k][d];
          for (int d = 0; d < rot_dim<D>; ++d) a.t[std::size_t(d)][sj] += a.tj[k][d];
        }
      }
      // 3. the sweep over this block's rows
      for (index_t i = b; i < e; ++i) {
        const auto si = std::size_t(i);
        vec xi, F;
        ang Tq;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si], F[d] = a.f[std::size_t(d)][si];
        for (int d = 0; d < rot_dim<D>; ++d) Tq[d] = a.t[std::size_t(d)][si];
        const T ri = a.radius[si];
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
          if (index_t(sj) >= e) {  // computed in step 1
            if (a.touching[sk]) F += a.pf[sk], Tq += a.ti[sk];
            continue;
          }
          vec dx, fij;
          ang tqi, tqj;
          T r2;
          if (!pair_touches(a, xi, ri, sj, dx, r2)) {
            pair_apart(a, sk);
            continue;
          }
          pair_contact(a, si, sj, sk, dx, r2, dt, fij, tqi, tqj);
          F += fij;
          Tq += tqi;
          for (int d = 0; d < D; ++d) a.f[std::size_t(d)][sj] -= fij[d];
          for (int d = 0; d < rot_dim<D>; ++d) a.t[std::size_t(d)][sj] += tqj[d];
        }
        finish_particle(a, i, xi, dt, kick, F, Tq);
      }
    }
  }
  /// The shadow correction (integrator.hpp) adds impulses to both bodies of a pair inside the
  /// pass, so it runs the single-thread pass only.
  [[nodiscard]] bool serial_forces() const {
    if constexpr (shadow_) return true;
    return particles.size() < parallel_threshold || thread_count() == 1;
  }

  /// One pass: row i adds its pair forces to i and (Newton's third law) to j > i; once row i is
  /// done every pair of i has been seen, so its walls and its half kick follow at once. With
  /// `drift`, particles are drifted in blocks ahead of the rows (row i reaches at most
  /// i + list bandwidth): the pass touches each particle while it is still in cache.
  /// The row loop repeats the block pass's on purpose: shared through one always-inline helper it
  /// measured 12 % slower on one thread (bed (a), 1570 → 1780 ms), the register allocation of
  /// this loop being what the speed against LIGGGHTS rests on.
  void forces_serial(T dt, T kick, bool drift) {
    const Arrays a = arrays();
    const index_t n = particles.size();
    index_t drifted = drift ? 0 : n;
    for (index_t i = 0; i < n; ++i) {
      if (drifted <= std::min(n - 1, i + bandwidth_)) {
        const index_t e = std::min(n, i + bandwidth_ + 64);
        kick_drift_block<false>(kick, dt, drifted, e);
        drifted = e;
      }
      const auto si = std::size_t(i);
      vec xi, F;
      ang Tq;
      for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si], F[d] = a.f[std::size_t(d)][si];
      for (int d = 0; d < rot_dim<D>; ++d) Tq[d] = a.t[std::size_t(d)][si];
      const T ri = a.radius[si];
      for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
        const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
        vec dx, fij;
        ang tqi, tqj;
        T r2;
        if (!pair_touches(a, xi, ri, sj, dx, r2)) {
          if constexpr (shadow_)
            if (a.touching[sk])
              shadow_pair_event(a, si, sj, dx, materials_.pair(a.material[si], a.material[sj]),
                                a.radius[si] * a.radius[sj] / (a.radius[si] + a.radius[sj]), dt);
          pair_apart(a, sk);
          continue;
        }
        pair_contact(a, si, sj, sk, dx, r2, dt, fij, tqi, tqj);
        F += fij;
        Tq += tqi;
        for (int d = 0; d < D; ++d) a.f[std::size_t(d)][sj] -= fij[d];
        for (int d = 0; d < rot_dim<D>; ++d) a.t[std::size_t(d)][sj] += tqj[d];
      }
      finish_particle(a, i, xi, dt, kick, F, Tq);
    }
  }

  /// Two passes without write races: pair forces (rows in parallel, one slot per pair), then
  /// each particle gathers its pairs through the list and its transpose.
  void forces_parallel(T dt, T kick) {
    const Arrays as = arrays();
    const index_t n = particles.size();
#pragma omp parallel
    {
      const Arrays a = as;
#pragma omp for schedule(static)
      for (index_t i = 0; i < n; ++i) {
        const auto si = std::size_t(i);
        vec xi;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si];
        const T ri = a.radius[si];
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          const auto sk = std::size_t(k), sj = std::size_t(a.partner[sk]);
          vec dx, fij;
          T r2;
          if (pair_touches(a, xi, ri, sj, dx, r2))
            pair_contact(a, si, sj, sk, dx, r2, dt, fij, a.ti[sk], a.tj[sk]);
          else
            pair_apart(a, sk);
        }
      }
#pragma omp for schedule(static)
      for (index_t i = 0; i < n; ++i) {
        const auto si = std::size_t(i);
        vec xi, F;
        ang Tq;
        for (int d = 0; d < D; ++d) xi[d] = a.x[std::size_t(d)][si], F[d] = a.f[std::size_t(d)][si];
        for (int d = 0; d < rot_dim<D>; ++d) Tq[d] = a.t[std::size_t(d)][si];
        for (index_t t = a.tstart[si]; t < a.tstart[si + 1]; ++t) {
          const auto k = std::size_t(a.tpair[t]);
          if (!a.touching[k]) continue;
          F -= a.pf[k];
          Tq += a.tj[k];
        }
        for (index_t k = a.start[si]; k < a.start[si + 1]; ++k) {
          if (!a.touching[k]) continue;
          F += a.pf[std::size_t(k)];
          Tq += a.ti[std::size_t(k)];
        }
        finish_particle(a, i, xi, dt, kick, F, Tq);
      }
    }
  }

  /// Walls of particle i, then stores F, M and applies the half kick.
  void finish_particle(const Arrays a, index_t i, const vec& xi, T dt, T kick, vec& F, ang& Tq) {
    const auto si = std::size_t(i);
    const auto nw = std::size_t(walls_.size());
    const T ri = a.radius[si];
    for (std::size_t w = 0; w < nw; ++w) {
      const Wall<T, D>& wl = walls_[w];
      const T dist = (xi - wl.point).dot(wl.normal);
      // fast path: most particles are far from every wall
      if (wl.active && dist < ri && dist > -ri) {
        wall_contact(i, w, xi, dist, dt, F, Tq);
      } else if (wall_touching_[si * nw + w]) {
        if constexpr (shadow_)  // left through the surface (not through the back of the wall)
          if (wl.active && dist >= ri) shadow_wall_event(si, w, ri - dist, dt);
        end_wall_contact(si * nw + w);
      }
    }
    const T hm = kick * a.inv_m[si], hi = kick * a.inv_i[si];
    for (int d = 0; d < D; ++d) {
      a.f[std::size_t(d)][si] = F[d];
      a.v[std::size_t(d)][si] += hm * F[d];
    }
    for (int d = 0; d < rot_dim<D>; ++d) {
      a.t[std::size_t(d)][si] = Tq[d];
      a.w[std::size_t(d)][si] += hi * Tq[d];
    }
  }

  // ------------------------------------------------------------------ shadow correction
  /// One contact's energy defect of this step, to be removed by an impulse along n: the pair's
  /// relative kinetic energy is to change by de (integrator.hpp). wall < 0: the pair (i, j);
  /// else particle i and wall `wall`.
  struct ShadowEvent {
    index_t i, j;
    int wall;
    T de;
  };
  /// The elastic normal force on body i (along +n) and the stored energy at overlap delta.
  static T shadow_elastic(const PairOf<Law, T>& p, T delta, T r_eff, T& fn) {
    if (!(delta > 0)) return fn = T(0);
    fn = Law::normal::force(p.normal, delta, r_eff).force;
    return Law::normal::energy(p.normal, delta, r_eff);
  }
  /// Pair (i, j) at separation r' = dx (x_i − x_j) now, r = r' − Δt (v_i − v_j)_{n+1/2} at the
  /// last step (exact: the drift is x += Δt v_{n+1/2}). Velocity Verlet changes the shadow
  /// energy H~ = T + V − Δt²/8 Σ |F_i|²/m_i by exactly the trapezoid-rule error of each
  /// contact's work, e = V(r') − V(r) + ½ (r' − r)·(f(r) + f(r')); de = −e. Onset/exit only:
  /// the radial (1D) error V(δ') − V(δ) − ½ (δ' − δ)(f(δ) + f(δ')) = ½ k δ δ' for Hooke, whose
  /// interior steps then sum to ~0 over a binary collision (the vector form's would not).
  void shadow_pair_event(const Arrays a, std::size_t si, std::size_t sj, const vec& dx,
                         const PairOf<Law, T>& p, T r_eff, T dt) {
    vec dv;
    for (int d = 0; d < D; ++d) dv[d] = a.v[std::size_t(d)][si] - a.v[std::size_t(d)][sj];
    const T rs = a.radius[si] + a.radius[sj];
    const vec r0 = dx - dt * dv;
    const T d1 = dx.norm(), d0 = r0.norm();
    T f0, f1;
    const T v0 = shadow_elastic(p, rs - d0, r_eff, f0), v1 = shadow_elastic(p, rs - d1, r_eff, f1);
    T e;
    if constexpr (Integrator::every_contact_step)
      e = v1 - v0 + T(0.5) * dt * dv.dot(f0 / d0 * r0 + f1 / d1 * dx);
    else
      e = v1 - v0 + T(0.5) * (d1 - d0) * (f0 + f1);
    if (e != T(0)) shadow_events_.push_back({index_t(si), index_t(sj), -1, -e});
  }
  /// Particle i and wall w (its own frame, infinite mass): dist_n = dist_{n+1} − Δt u_{n+1/2}.
  void shadow_wall_event(std::size_t si, std::size_t w, T delta, T dt) {
    const auto& wl = walls_[w];
    const T u = (particles.velocity(index_t(si)) - wl.velocity).dot(wl.normal);
    const auto& p = materials_.pair(particles.material[si], wl.material);
    const T r = particles.radius[si];
    T f0, f1;
    const T v0 = shadow_elastic(p, delta + dt * u, r, f0), v1 = shadow_elastic(p, delta, r, f1);
    const T e = v1 - v0 + T(0.5) * dt * u * (f0 + f1);
    if (e != T(0)) shadow_events_.push_back({index_t(si), -1, int(w), -e});
  }
  /// After the step's last half kick: each event's impulse J n on i (−J n on j), n along the
  /// line of centres now (or the wall normal), changes the relative kinetic energy ½ m* u²,
  /// u = (v_i − v_j)·n, by exactly de, in pass order, each seeing the velocities left by the
  /// one before. A removal larger than ½ m* u² (u ≈ 0 at the turning point of a contact) stops
  /// the normal motion and carries the rest to the next step, when u has grown again.
  void apply_shadow_events() {
    shadow_carry_.clear();
    for (const auto& e : shadow_events_) {
      const auto si = std::size_t(e.i), sj = std::size_t(e.j);
      const bool pair = e.wall < 0;
      const T inv_i = particles.inv_mass[si], inv_j = pair ? particles.inv_mass[sj] : T(0);
      vec n, vj;
      if (pair) {
        n = separation(e.i, e.j).normalized();
        vj = particles.velocity(e.j);
      } else {
        n = walls_[std::size_t(e.wall)].normal;
        vj = walls_[std::size_t(e.wall)].velocity;
      }
      const T u = (particles.velocity(e.i) - vj).dot(n), inv = inv_i + inv_j;
      const T u2 = u * u + 2 * e.de * inv;
      if (u2 < 0) shadow_carry_.push_back({e.i, e.j, e.wall, u2 / (2 * inv)});
      const T J = (std::copysign(std::sqrt(std::max(u2, T(0))), u) - u) / inv;
      for (int d = 0; d < D; ++d) {
        particles.v[std::size_t(d)][si] += J * inv_i * n[d];
        if (pair) particles.v[std::size_t(d)][sj] -= J * inv_j * n[d];
      }
    }
    shadow_events_.swap(shadow_carry_);
  }

  void end_wall_contact(std::size_t slot) {
    wall_touching_[slot] = 0;
    wall_force_[slot].setZero();
    wall_hist_.clear(slot);
  }

  /// Contact of particle i (at x, signed distance dist to the wall plane, |dist| < R_i) with
  /// wall w; adds its force and torque to F and Tq.
  void wall_contact(index_t i, std::size_t w, const vec& x, T dist, T dt, vec& F, ang& Tq) {
    const auto si = std::size_t(i);
    const std::size_t slot = si * walls_.size() + w;
    const auto& wl = walls_[w];
    if (wl.bounded() && (x - dist * wl.normal - wl.point).dot(wl.edge) < 0) {
      if (wall_touching_[slot]) end_wall_contact(slot);
      return;
    }
    [[maybe_unused]] bool onset = false;
    if constexpr (shadow_) onset = !wall_touching_[slot];
    wall_touching_[slot] = 1;
    ContactKinematics<T, D> c;
    c.n = wl.normal;
    c.delta = particles.radius[si] - dist;
    c.r_eff = particles.radius[si];
    c.m_eff = particles.mass[si];
    const ang wi = particles.omega(i);
    // lever arm: the distance to the plane, or the full radius (LeverArm::radius)
    const T arm = Law::lever_arm == LeverArm::radius ? c.r_eff : dist;
    c.v_rel = particles.velocity(i) - wl.velocity - cross<T, D>(ang(arm * wi), c.n);
    c.w_rel = wi;
    c.dt = dt;
    const auto res = Law::evaluate(materials_.pair(particles.material[si], wl.material), c,
                                   detail::history_at(wall_hist_.tangential.data(), slot),
                                   detail::history_at(wall_hist_.rolling.data(), slot),
                                   detail::history_at(wall_hist_.twisting.data(), slot));
    if constexpr (shadow_)
      if (Integrator::every_contact_step || onset) shadow_wall_event(si, w, c.delta, dt);
    const vec f = res.fn * c.n + res.ft;
    wall_force_[slot] = f;
    F += f;
    Tq += -arm * cross<T, D>(c.n, res.ft) + res.couple;
  }

  Domain<T, D> domain_;
  PairTable<Law, T> materials_;
  std::vector<Wall<T, D>> walls_;
  NeighborList<T, D> list_;
  std::array<SoaArray<T>, D> x_ref_;
  // per-pair and per-wall-contact state, staggered like the particle arrays
  SoaArray<vec> pair_force_, next_pf_;
  History hist_, next_hist_;
  SoaArray<ang> torque_i_, torque_j_;
  SoaArray<std::uint8_t> touching_, next_touching_;  ///< pair in contact at the last step
  SoaArray<vec> wall_force_;
  History wall_hist_;
  SoaArray<std::uint8_t> wall_touching_;
  std::vector<ShadowEvent> shadow_events_, shadow_carry_;  ///< this step's defects (shadow_)
  T skin_ = 0;
  index_t bandwidth_ = 0;  ///< largest j − i of a listed pair (i, j)
  double neighbor_seconds_ = 0;
  T checked_dt_ = -1;
  T time_ = 0;
  long step_ = 0;
  bool ready_ = false;
};

}  // namespace lbdem::dem
