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
// The jobs of a step live in their own headers, each working on the shared state
// (system_state.hpp): drift.hpp (kick–drift, skin test), force_passes.hpp (pair contacts, the
// serial and parallel passes), wall_contacts.hpp, shadow_correction.hpp, step_limits.hpp,
// guards.hpp, contact_output.hpp (energies, contact export) and system_checkpoint.hpp (save and
// load of the run-time state for a bitwise restart).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/contact_output.hpp"
#include "lbdem/dem/contact_view.hpp"
#include "lbdem/dem/domain.hpp"
#include "lbdem/dem/drift.hpp"
#include "lbdem/dem/force_passes.hpp"
#include "lbdem/dem/guards.hpp"
#include "lbdem/dem/integrator.hpp"
#include "lbdem/dem/material.hpp"
#include "lbdem/dem/model.hpp"
#include "lbdem/dem/neighbor_list.hpp"
#include "lbdem/dem/pair_table.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/dem/shadow_correction.hpp"
#include "lbdem/dem/step_limits.hpp"
#include "lbdem/dem/system_checkpoint.hpp"
#include "lbdem/dem/system_state.hpp"
#include "lbdem/dem/time_step.hpp"
#include "lbdem/dem/wall.hpp"

namespace lbdem::dem {

template <class M>
class System : protected detail::SystemState<M> {
  static_assert(DemModel<M>,
                "lbdem::dem::System<M>: M must be a DEM model with `real` (float or double), "
                "`dim` (2 or 3) and `contact_law`, e.g. dem::Model<double, 3, dem::PaperLaw>");
  using State = detail::SystemState<M>;

 public:
  using T = typename M::real;
  static constexpr int D = M::dim;
  using Law = typename M::contact_law;
  using Integrator = integrator_of<M>;
  using vec = Vec<T, D>;
  using ang = Ang<T, D>;
  /// The law's own material: density and one parameter block per slot.
  using material_type = MaterialOf<Law, T>;

  static_assert(IntegratorPolicy<Integrator>,
                "lbdem::dem::System<M>: M::integrator must be an integration policy with "
                "shadow_correction, every_contact_step and name, e.g. dem::VelocityVerlet or "
                "dem::ShadowCorrectedVerlet");

  using State::fluid_density;  ///< buoyancy: gravity acts on (m − ρ_f V)
  using State::gravity;
  using State::particles;
  using State::settings;

  explicit System(const Domain<T, D>& domain) : State(domain) { domain_.validate(); }

  // ------------------------------------------------------------------ set-up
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
    detail::Guards<M>::check_inside(*this);
    const index_t n = particles.size();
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
    if (step_ == 0) detail::Guards<M>::check_start_overlaps(*this);
    detail::Drift<M>::reset_forces(*this);
    detail::ForcePasses<M>::compute(*this, T(0), T(0), detail::DriftInPass::no);
    ready_ = true;
    checked_dt_ = T(-1);
  }

  /// Advances by one velocity-Verlet step.
  void step(T dt) {
    using Drift = detail::Drift<M>;
    using Passes = detail::ForcePasses<M>;
    if (!ready_) initialize();
    if (dt != checked_dt_) check_time_step(dt);
    const T h = T(0.5) * dt;
    if (this->serial_forces()) {
      // A read-only pass decides whether this step's drift takes a particle beyond skin/2 of
      // its position at the last list build; if not, one pass drifts and computes the forces.
      const bool moved_far = Drift::moves_beyond_skin(*this, h, dt);
      for (auto& w : walls_) w.point += dt * w.velocity;
      if (moved_far) {
        Drift::kick_drift(*this, h, dt, 0, particles.size());
        rebuild();
      }
      Passes::compute(*this, dt, h, moved_far ? detail::DriftInPass::no : detail::DriftInPass::yes);
    } else {
      // the drift pass measures the displacements (the same expression as moves_beyond_skin)
      const bool moved_far =
          Drift::kick_drift(*this, h, dt, 0, particles.size()) > T(0.25) * skin_ * skin_;
      for (auto& w : walls_) w.point += dt * w.velocity;
      if (moved_far) rebuild();
      Passes::compute(*this, dt, h, detail::DriftInPass::no);
    }
    if constexpr (State::shadow) detail::ShadowCorrection<M>::apply(*this);
    ++step_;
    time_ += dt;
    if (settings.check_interval > 0 && step_ % settings.check_interval == 0) check_state();
  }
  void run(T dt, long steps) {
    for (long s = 0; s < steps; ++s) step(dt);
  }

  // ------------------------------------------------------------------ checkpoints
  /// Writes the run-time state under `prefix` (system_checkpoint.hpp lists it).
  void save(io::CheckpointWriter& w, std::string_view prefix) const {
    detail::SystemCheckpoint<M>::save(*this, w, prefix);
  }
  /// Restores a system built from the same inputs (materials, walls, particles) to the saved
  /// state; the next step continues it bit for bit.
  void load(const io::CheckpointReader& r, std::string_view prefix) {
    detail::SystemCheckpoint<M>::load(*this, r, prefix);
  }

  // ------------------------------------------------------------------ guards
  /// Contact time and stable step over the material pairs present (particles and walls), from
  /// the law's normal slot: Hooke t_c and 2 (√(1+ζ²) − ζ)/ω0, Hertz the Rayleigh time.
  [[nodiscard]] StepLimits<T> step_limits() const {
    return dem::step_limits(materials_, particles, walls_);
  }
  /// Refuses Δt above the stable limit; warns above the law's advised step (t_c/20 for Hooke,
  /// T_R/5 for Hertz) unless settings.warn_small_step is false.
  void check_time_step(T dt) {
    dem::check_time_step(dt, step_limits(), settings);
    checked_dt_ = dt;
  }
  /// Stops the run (StabilityError) on a non-finite state, a particle outside a bounded axis of
  /// the domain, or an overlap above settings.max_overlap.
  void check_state() const { detail::Guards<M>::check_state(*this); }

  // ------------------------------------------------------------------ diagnostics
  [[nodiscard]] T kinetic_energy() const { return Output::kinetic_energy(*this); }
  /// Elastic energy stored in the normal springs (tangential springs not included).
  [[nodiscard]] T elastic_energy() const { return Output::elastic_energy(*this); }
  /// Potential energy in gravity, −Σ (m − ρ_f V) g·x.
  [[nodiscard]] T potential_energy() const { return Output::potential_energy(*this); }
  /// Total force exerted by the particles on wall w (minus the sum of its contact forces).
  [[nodiscard]] vec wall_force(int w) const { return Output::wall_force(*this, w); }
  [[nodiscard]] index_t contact_count() const {
    index_t c = 0;
    for_each_contact([&](const ContactRecord<T, D>&) { ++c; });
    return c;
  }
  /// Calls f(ContactRecord) for every active contact (pairs first, then walls).
  template <class F>
  void for_each_contact(F&& f) const {
    Output::for_each_contact(*this, std::forward<F>(f));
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
  using Output = detail::ContactOutput<M>;
  using State::bandwidth_;
  using State::checked_dt_;
  using State::domain_;
  using State::hist_;
  using State::list_;
  using State::materials_;
  using State::neighbor_seconds_;
  using State::next_hist_;
  using State::next_pf_;
  using State::next_touching_;
  using State::pair_force_;
  using State::ready_;
  using State::shadow_events_;
  using State::skin_;
  using State::step_;
  using State::time_;
  using State::torque_i_;
  using State::torque_j_;
  using State::touching_;
  using State::wall_force_;
  using State::wall_hist_;
  using State::wall_touching_;
  using State::walls_;
  using State::x_ref_;

  /// Wraps periodic axes, rebuilds the neighbour list and carries each kept pair's contact state
  /// (touching flag, last force, histories) to its new slot.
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
};

}  // namespace lbdem::dem
