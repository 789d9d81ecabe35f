#pragma once
// Solver<Model>: fluid + particles + coupling + DEM sub-cycling, composed at compile time.
//
// One coupled step (docs/design.md §5), Δt the LBM step:
//   1. map the particles to the lattice (physical → lattice units; the centre of cell (0,0,0) is
//      at lo + Δx/2, lo the DEM domain's lower corner): coverage, solid velocity u_p + ω × r;
//   2. one fluid step with the coupling's hook inside the collide–stream sweep (PSM: the solid
//      collision in covered cells; bounce-back: refill before, solid nodes swept as scratch,
//      surface links after);
//   3. reduce the per-cell or per-link forces to a force and torque per particle, convert to
//   physical units
//      and write them into the particles' f_ext / t_ext (the solver owns those arrays);
//   4. n = ceil(Δt / Δt_DEM) DEM sub-steps of Δt/n with the hydrodynamic load held fixed,
//      Δt_DEM = t_c/20 (Hooke; T_R/5 for Hertz) unless settings.dem_substeps is given.
// The model's step_order slot (step_order.hpp) sets which particle velocity step 1 imprints (this
// step's or the previous one's), whether step 4 sub-cycles or takes one DEM step of Δt, and how
// the load enters the particles' velocity Verlet; its limiter slot (lbm/limiter.hpp) whether the
// fluid limits each cell's update so that no population turns negative (limiter_last() reports).
// The coupling scheme is driven through its contract alone (coupling/scheme.hpp) and checks the
// regime it is asked to run at initialize().
// Gravity (GravityMode):
//   buoyancy (default): particles feel (m − ρ_f V) g, the fluid carries no gravity (so no
//     hydrostatic pressure gradient to resolve; a bed at rest feels no net fluid force);
//   both: particles feel m g and the fluid ρ_f g (Guo force); buoyancy then comes from the
//     resolved hydrostatic pressure on the particle surface.
// A dry model (coupling::None, no lattice) holds a DEM system only; a fluid-only model holds a
// fluid only. Guards at initialize(): fewer than settings.min_cells_per_diameter cells across the
// smallest particle warns; a density ratio ρ_s/ρ_f below settings.min_density_ratio is an error
// (explicit coupling without virtual mass is unstable for light particles, see
// docs/guide-coupling.md); with virtual mass (settings.added_mass_coefficient = C_m > 0) the limit
// is max(settings.min_density_ratio_added_mass, settings.min_density_ratio − 2 C_m). With virtual
// mass, f_ext / t_ext hold the hydrodynamic load plus the virtual-mass return m_a a.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/coupling/scheme.hpp"
#include "lbdem/dem/system.hpp"
#include "lbdem/io/checkpoint.hpp"
#include "lbdem/io/state_io.hpp"
#include "lbdem/lbm/domain.hpp"
#include "lbdem/lbm/fluid.hpp"
#include "lbdem/lbm/hook.hpp"
#include "lbdem/lbm/limiter.hpp"
#include "lbdem/solver/model.hpp"
#include "lbdem/solver/scene.hpp"
#include "lbdem/solver/step_order.hpp"
#include "lbdem/units/converter.hpp"

namespace lbdem::solver {

/// Physical scales of the lattice (SI): spacing, time step, fluid density.
struct FluidUnits {
  double dx = 0;
  double dt = 0;
  double rho = 0;
};

enum class GravityMode { buoyancy, both };

struct Settings {
  GravityMode gravity_mode = GravityMode::buoyancy;
  long dem_substeps = 0;                ///< 0: n = ceil(Δt / Δt_DEM) from the contact time
  double dem_step_fraction = 1.0 / 20;  ///< Δt_DEM = fraction × t_c (Hooke)
  double min_cells_per_diameter = 6;    ///< warn below (docs/design.md §6)
  double min_density_ratio = 1.0;       ///< refuse ρ_s/ρ_f below (see docs/guide-coupling.md)
  /// Virtual mass C_m (Schwarz, Kempe & Fröhlich 2015): particles are integrated with inertia
  /// m + C_m ρ_f V (rotation: I (1 + C_m ρ_f V / m)) and receive C_m ρ_f V a back, a their
  /// acceleration over the previous LBM step; the steady physics is unchanged and the explicit
  /// coupling stays stable for light particles. 0: off; 1/2 for spheres, 1 for disks.
  double added_mass_coefficient = 0;
  /// With virtual mass the limit is max(this, min_density_ratio − 2 C_m): the fully covered
  /// cells' error then grows by (C_m − 1)/(ρ_s/ρ_f + C_m) per step (measured: stable down to
  /// 0.01 with C_m = 1/2, from 0.5 with C_m = 1/4; docs/validation-coupling.md).
  double min_density_ratio_added_mass = 0.01;
  /// Radius the fluid sees, as a fraction of the contact radius. 2D disks in contact seal the
  /// pore space (no flow between touching disks); a ratio below 1 (e.g. 0.8, Kumar, Soga &
  /// Delenne 2012) reopens it. 1 in 3D, where pores connect anyway.
  double hydrodynamic_radius_ratio = 1.0;
  double max_hydrostatic_density_variation = 0.02;  ///< warn above 3 |g| H (lattice units)
  /// Run a coupling configuration its scheme refuses as unstable (to study the instability).
  bool allow_unstable_coupling = false;
};

namespace detail {
struct Empty {};

template <class M, bool Fluid = has_fluid_v<M>>
struct FluidTypes {
  using fluid = Empty;
  using coupling_state = Empty;
};
template <class M>
struct FluidTypes<M, true> {
  using L = typename M::lattice;
  using T = typename M::real;
  static constexpr bool couples = M::coupling::couples && has_particles_v<M>;

  // The coupling slot names its state (PsmCoupling, BounceBackCoupling, ...); the state names
  // the fluid's hook.
  template <bool C, class = void>
  struct State {
    using type = Empty;
    using hook = lbm::NoHook;
  };
  template <class V>
  struct State<true, V> {
    using type = typename M::coupling::template state<L, T>;
    using hook = decltype(std::declval<const type&>().hook());
  };
  using coupling_state = typename State<couples>::type;
  static_assert(!couples || coupling::CouplingState<coupling_state, L, T>,
                "lbdem::solver::Solver<M>: M::coupling::state<L, T> must meet the coupling "
                "contract of coupling/scheme.hpp: map(centres, radii, velocities, omegas), "
                "hook(), force(p) and torque(p)");
  using hook = typename State<couples>::hook;
  using fluid = lbm::Fluid<L, T, typename M::collision, typename M::streaming, typename M::forcing,
                           hook, limiter_of<M>>;
};

/// The model's collision operator at relaxation time tau: M::make_collision(tau) if the model
/// names one, else C(tau), else (a wrapper such as Smagorinsky) C(C::inner_type(tau)).
template <class M>
auto collision_for(double tau) {
  using C = typename M::collision;
  if constexpr (requires { M::make_collision(tau); })
    return M::make_collision(tau);
  else if constexpr (std::is_constructible_v<C, double>)
    return C(tau);
  else
    return C(typename C::inner_type(tau));
}

template <class M, bool Particles = has_particles_v<M>>
struct DemTypes {
  using system = Empty;
};
template <class M>
struct DemTypes<M, true> {
  using system = dem::System<dem::Model<typename M::real, M::dim, typename M::contact_law>>;
};
}  // namespace detail

template <class M>
class Solver {
  static_assert(SolverModel<M>,
                "lbdem::solver::Solver<M>: M must be a model with `real`, `lattice`, "
                "`contact_law`, `coupling` and `dim`, e.g. solver::Model<double, D3Q19, "
                "BGK<D3Q19,double>, AA, dem::PaperLaw, coupling::PaperPsm> or DryModel/FluidModel");
  static_assert(!M::coupling::couples || (has_fluid_v<M> && has_particles_v<M>),
                "lbdem::solver::Solver<M>: a coupling scheme needs both a lattice and a contact "
                "law; use coupling::None for a dry or a fluid-only model");
  static_assert(StepOrderPolicy<step_order_of<M>>,
                "lbdem::solver::Solver<M>: M::step_order must be a solver::StepOrder<...> (e.g. "
                "SteppedTogether or MechSysStepOrder)");

 public:
  using T = typename M::real;
  static constexpr int D = M::dim;
  static constexpr bool has_fluid = has_fluid_v<M>;
  static constexpr bool has_particles = has_particles_v<M>;
  static constexpr bool coupled = M::coupling::couples;
  using order = step_order_of<M>;
  using vec = Vec<T, D>;
  using ang = dem::Ang<T, D>;
  using fluid_type = typename detail::FluidTypes<M>::fluid;
  using dem_type = typename detail::DemTypes<M>::system;
  using coupling_type = typename detail::FluidTypes<M>::coupling_state;

  Settings settings;
  vec gravity = vec::Zero();             ///< m/s²
  vec fluid_acceleration = vec::Zero();  ///< extra body force per unit mass on the fluid (drive)

  /// Dry DEM: particles only, time step dt.
  Solver(const dem::Domain<T, D>& domain, T dt) requires(!has_fluid && has_particles)
      : dt_(double(dt)) {
    require(dt > 0 && std::isfinite(dt), "time step dt = ", dt, " s must be finite and > 0");
    dem_.emplace(domain);
  }

  /// Fluid only.
  template <class Collision>
  Solver(lbm::Domain<D> fluid_domain, FluidUnits units,
         Collision collision) requires(has_fluid && !has_particles)
      : dt_(units.dt), units_(checked(units)) {
    fluid_.emplace(std::move(fluid_domain), collision);
  }

  /// Fluid and particles; the fluid grid must span the DEM domain exactly (n_a Δx = L_a).
  template <class Collision>
  Solver(const dem::Domain<T, D>& domain, lbm::Domain<D> fluid_domain, FluidUnits units,
         Collision collision) requires(has_fluid&& has_particles)
      : dt_(units.dt), units_(checked(units)) {
    for (int a = 0; a < D; ++a) {
      const double L = double(domain.hi[a] - domain.lo[a]);
      const double n = double(fluid_domain.size[static_cast<std::size_t>(a)]);
      require(std::abs(n * units.dx - L) <= 1e-9 * L, "Solver: the fluid grid (", n, " cells of ",
              units.dx, " m = ", n * units.dx, " m) must span the DEM domain along axis ", a, " (",
              L, " m)");
      require(domain.periodic[static_cast<std::size_t>(a)] == fluid_domain.periodic(a),
              "Solver: axis ", a, " is ",
              domain.periodic[static_cast<std::size_t>(a)] ? "" : "not ",
              "periodic for the particles but ", fluid_domain.periodic(a) ? "" : "not ",
              "periodic for the fluid; both must agree");
    }
    dem_.emplace(domain);
    fluid_.emplace(std::move(fluid_domain), collision);
    if constexpr (coupled) {
      std::array<bool, D> periodic{};
      for (int a = 0; a < D; ++a) periodic[static_cast<std::size_t>(a)] = domain.periodic[a];
      coupling_.emplace(fluid_->grid(), periodic);
    }
  }

  /// Fluid and particles (or a fluid alone) from a physical scene (scene.hpp): Δx from the
  /// resolution, Δt and τ from the time-step choice (units::Converter, with its guards), the box
  /// snapped to whole cells, one box for the DEM and the fluid, the model's collision at that τ.
  explicit Solver(const Scene<D>& scene) requires(has_fluid)
      : Solver(derive(scene), [](double tau) { return detail::collision_for<M>(tau); }) {}
  /// The same with the collision operator made by make_collision(tau) (e.g. an LES constant).
  template <class MakeCollision>
  requires(has_fluid&& std::invocable<MakeCollision&, double>)
      Solver(const Scene<D>& scene, MakeCollision&& make_collision)
      : Solver(derive(scene), make_collision) {}

  Solver(const Solver&) = delete;  // the fluid's hook points into this object
  Solver& operator=(const Solver&) = delete;

  [[nodiscard]] dem_type& dem() requires has_particles { return *dem_; }
  [[nodiscard]] const dem_type& dem() const requires has_particles { return *dem_; }
  [[nodiscard]] fluid_type& fluid() requires has_fluid { return *fluid_; }
  [[nodiscard]] const fluid_type& fluid() const requires has_fluid { return *fluid_; }
  [[nodiscard]] const coupling_type& coupling() const requires coupled { return *coupling_; }
  [[nodiscard]] const FluidUnits& units() const { return units_; }
  /// The physical ↔ lattice conversion of a solver built from a Scene (its inputs, τ, Ma, the
  /// scales of every quantity; to_json() for a run's summary).
  [[nodiscard]] const units::Converter& converter() const {
    require(converter_.has_value(), "Solver::converter(): this solver was not built from a Scene");
    return *converter_;
  }

  /// Applies settings and gravity, checks the guards, sets the DEM sub-steps. Called by the first
  /// step(); call again after changing settings, gravity or particles.
  void initialize() {
    if constexpr (has_particles) {
      auto& sys = *dem_;
      sys.gravity = gravity;
      sys.fluid_density = T(0);
      if constexpr (has_fluid) {
        if (settings.gravity_mode == GravityMode::buoyancy) sys.fluid_density = T(units_.rho);
        check_particles();
        if constexpr (coupled) set_added_inertia();
      }
      substeps_ = 1;
      if constexpr (has_fluid && order::dem_substeps == DemSubsteps::one) {
        require(settings.dem_substeps <= 1,
                "Solver: settings.dem_substeps = ", settings.dem_substeps,
                " but the model's step order takes one DEM step per fluid step "
                "(DemSubsteps::one); leave it 0 or use a step order with sub-cycling");
        if (sys.particles.size() > 0) {
          const auto lim = sys.step_limits();
          require(dt_ <= double(lim.stable_step), "Solver: the fluid step dt = ", dt_,
                  " s exceeds the DEM's stable limit ", double(lim.stable_step), " s (", lim.where,
                  ") and the model's step order takes one DEM step per fluid step "
                  "(DemSubsteps::one); allowed range (0, ",
                  double(lim.stable_step),
                  "]: refine the time step or sub-cycle (DemSubsteps::from_contact_time)");
        }
      } else if (settings.dem_substeps > 0) {
        substeps_ = settings.dem_substeps;
      } else if constexpr (has_fluid) {
        if (sys.particles.size() > 0) {
          const auto lim = sys.step_limits();
          const double dt_dem = double(lim.contact_time) * settings.dem_step_fraction;
          if (std::isfinite(dt_dem) && dt_dem > 0)
            substeps_ = std::max(1L, static_cast<long>(std::ceil(dt_ / dt_dem * (1 - 1e-12))));
        }
      }
    }
    if constexpr (has_fluid) {
      vec a = fluid_acceleration;
      if (settings.gravity_mode == GravityMode::both || !has_particles) a += gravity;
      const double to_lat = units_.dt * units_.dt / units_.dx;
      if constexpr (requires(fluid_type & f) { f.forcing().value; }) {
        for (int d = 0; d < D; ++d)
          fluid_->forcing().value[static_cast<std::size_t>(d)] = T(double(a[d]) * to_lat);
      } else {
        require(a.isZero(),
                "Solver: the model's forcing scheme has no body force, but gravity in "
                "the fluid or a fluid acceleration was set");
      }
    }
    ready_ = true;
  }

  /// One step: Δt of fluid (if any) and n DEM sub-steps of Δt/n (if particles).
  void step() {
    if (!ready_) initialize();
    if constexpr (coupled) {
      exchange();
      if constexpr (order::hydro_kick == HydroKick::full_step) redo_last_half_kick();
    } else if constexpr (has_fluid) {
      fluid_->step();
    }
    if constexpr (has_particles) {
      const T h = T(dt_ / double(substeps_));
      for (long s = 0; s < substeps_; ++s) dem_->step(h);
    }
    ++steps_;
  }
  void run(long steps) {
    for (long s = 0; s < steps; ++s) step();
  }

  // --- checkpoints --------------------------------------------------------------------------
  /// Kind and schema version of the files save_checkpoint() writes.
  static constexpr const char* checkpoint_kind = "lbdem-solver";
  static constexpr std::uint64_t checkpoint_version = 1;

  /// The configuration a checkpoint records and load() insists on: the lattice, D, Q, the real
  /// type and its size, the policies, the grid, the particle count and the time step.
  [[nodiscard]] static std::string policies() {
    std::string p = message("coupling ", M::coupling::name);
    if constexpr (has_fluid) p += ", " + fluid_type::policies();
    if constexpr (has_particles) p += message(", integrator ", dem_type::Integrator::name);
    return p;
  }

  /// Writes the whole run-time state under `prefix`: the step counters, the fluid, the DEM
  /// system, the coupling's carried state (bounce-back's marking; the PSM rebuilds all of its own
  /// each step) and the exchange's per-particle history (previous velocities for the virtual
  /// mass, the lagged solid velocity, the last hydrodynamic load).
  void save(io::CheckpointWriter& w, std::string_view prefix) const {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    write_configuration(w, n("config"));
    w.write(n("steps"), static_cast<std::int64_t>(steps_));
    w.write(n("substeps"), static_cast<std::int64_t>(substeps_));
    io::write_flag(w, n("ready"), ready_);
    if constexpr (has_fluid) fluid_->save(w, n("fluid"));
    if constexpr (has_particles) dem_->save(w, n("dem"));
    if constexpr (coupled) {
      if constexpr (requires { coupling_->save(w, prefix); }) coupling_->save(w, n("coupling"));
      io::write_raw(w, n("prev_v"), st_.prev_v), io::write_raw(w, n("prev_w"), st_.prev_w);
      io::write_raw(w, n("last_v"), st_.last_v), io::write_raw(w, n("last_w"), st_.last_w);
      io::write_raw(w, n("last_f"), st_.last_f), io::write_raw(w, n("last_t"), st_.last_t);
    }
  }
  /// Restores a solver built from the same inputs (the same scene, particles, settings and
  /// gravity) to the saved state: the next step() continues the saved run bit for bit. Refuses
  /// a checkpoint of another configuration with a message naming what differs.
  void load(const io::CheckpointReader& r, std::string_view prefix) {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    check_configuration(r, n("config"));
    initialize();  // settings, gravity, forcing and added inertia as a fresh run has them
    std::int64_t steps = 0, substeps = 0;
    r.read(n("steps"), steps);
    r.read(n("substeps"), substeps);
    require(substeps == substeps_, "DEM sub-steps per fluid step: the checkpoint has ", substeps,
            ", this solver ", substeps_,
            " (a different contact law, material or settings.dem_substeps)");
    if constexpr (has_fluid) fluid_->load(r, n("fluid"));
    if constexpr (has_particles) dem_->load(r, n("dem"));
    if constexpr (coupled) {
      if constexpr (requires { coupling_->load(r, prefix); }) coupling_->load(r, n("coupling"));
      io::read_raw(r, n("prev_v"), st_.prev_v), io::read_raw(r, n("prev_w"), st_.prev_w);
      io::read_raw(r, n("last_v"), st_.last_v), io::read_raw(r, n("last_w"), st_.last_w);
      io::read_raw(r, n("last_f"), st_.last_f), io::read_raw(r, n("last_t"), st_.last_t);
    }
    steps_ = long(steps);
    ready_ = true;
  }
  /// save() into its own file (kind "lbdem-solver"), written atomically (io/checkpoint.hpp).
  void save_checkpoint(const std::filesystem::path& path) const {
    io::CheckpointWriter w(path, checkpoint_kind, checkpoint_version);
    save(w, "solver");
    w.commit();
  }
  void load_checkpoint(const std::filesystem::path& path) {
    const io::CheckpointReader r(path, checkpoint_kind);
    require(r.version() == checkpoint_version, "checkpoint '", path.string(), "' has version ",
            r.version(), ", this build reads ", checkpoint_version);
    load(r, "solver");
  }

  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] long steps() const { return steps_; }
  [[nodiscard]] double time() const { return double(steps_) * dt_; }
  [[nodiscard]] long dem_substeps() const { return substeps_; }

  /// Converts a position to lattice coordinates (cell centres at integers).
  [[nodiscard]] vec to_lattice_position(const vec& x) const requires(has_fluid&& has_particles) {
    vec r;
    for (int a = 0; a < D; ++a)
      r[a] = T((double(x[a]) - double(dem_->domain().lo[a])) / units_.dx - 0.5);
    return r;
  }
  [[nodiscard]] double force_scale() const {
    return units_.rho * std::pow(units_.dx, D + 1) / (units_.dt * units_.dt);
  }
  [[nodiscard]] double torque_scale() const { return force_scale() * units_.dx; }
  /// What the fluid's population limiter did in the last step: cells limited and the momentum
  /// their updates lost (physical units, N s; 2D: per unit depth). Only with a limiter.
  struct LimiterReport {
    double cells = 0;
    vec momentum = vec::Zero();
  };
  [[nodiscard]] LimiterReport limiter_last() const requires(has_fluid&& limiter_of<M>::active) {
    return report(fluid_->limiter_last());
  }
  /// The same summed over all steps since the fluid was built.
  [[nodiscard]] LimiterReport limiter_total() const requires(has_fluid&& limiter_of<M>::active) {
    return report(fluid_->limiter_total());
  }

 private:
  /// What a Scene gives the solver: the snapped box, the fluid domain, the units, the converter.
  struct Derived {
    dem::Domain<T, D> box;
    lbm::Domain<D> fluid;
    FluidUnits units;
    units::Converter converter;
  };
  static Derived derive(const Scene<D>& sc) {
    sc.validate();
    units::PhysicalInputs in;
    in.dimension = D;
    in.nu = sc.fluid.viscosity / sc.fluid.density, in.rho = sc.fluid.density;
    in.dx = sc.dx, in.cells_per_diameter = sc.cells_per_diameter, in.diameter = sc.diameter;
    in.velocity = sc.velocity, in.u_lattice = sc.u_lattice, in.tau = sc.tau, in.dt = sc.dt;
    using C = typename M::collision;
    in.collision = lbm::single_relaxation_time<C> ? units::Collision::bgk : units::Collision::trt;
    units::Converter conv(in);
    dem::Domain<T, D> box;
    lbm::Domain<D> fd;
    for (int a = 0; a < D; ++a) {
      const auto n = static_cast<index_t>(std::ceil(sc.size[std::size_t(a)] / conv.dx() - 1e-9));
      fd.size[std::size_t(a)] = std::max<index_t>(n, 1);
      box.lo[a] = T(0), box.hi[a] = T(double(fd.size[std::size_t(a)]) * conv.dx());
    }
    for (int f = 0; f < 2 * D; ++f) fd.faces[std::size_t(f)] = sc.faces[std::size_t(f)];
    for (int a = 0; a < D; ++a) box.periodic[std::size_t(a)] = fd.periodic(a);
    return {box, std::move(fd), FluidUnits{conv.dx(), conv.dt(), sc.fluid.density}, conv};
  }
  template <class Make>
  Solver(Derived d, Make&& make) requires(has_fluid&& has_particles)
      : Solver(d.box, std::move(d.fluid), d.units, make(d.converter.tau())) {
    converter_.emplace(d.converter);
  }
  template <class Make>
  Solver(Derived d, Make&& make) requires(has_fluid && !has_particles)
      : Solver(std::move(d.fluid), d.units, make(d.converter.tau())) {
    converter_.emplace(d.converter);
  }

  static FluidUnits checked(FluidUnits u) {
    require(u.dx > 0 && std::isfinite(u.dx), "Solver: lattice spacing dx = ", u.dx,
            " m must be finite and > 0");
    require(u.dt > 0 && std::isfinite(u.dt), "Solver: time step dt = ", u.dt,
            " s must be finite and > 0");
    require(u.rho > 0 && std::isfinite(u.rho), "Solver: fluid density rho = ", u.rho,
            " kg/m^3 must be finite and > 0");
    return u;
  }

  template <class Tally>
  [[nodiscard]] LimiterReport report(const Tally& t) const {
    LimiterReport r;
    r.cells = double(t.cells);
    const double ms = force_scale() * units_.dt;  // lattice momentum → N s
    for (int a = 0; a < D; ++a) r.momentum[a] = T(double(t.momentum[a]) * ms);
    return r;
  }

  [[nodiscard]] std::string cells_text() const {
    if constexpr (has_fluid) {
      const auto& g = fluid_->grid();
      return D == 3 ? message(g.size(0), " x ", g.size(1), " x ", g.size(2))
                    : message(g.size(0), " x ", g.size(1));
    } else {
      return "none";
    }
  }
  [[nodiscard]] std::int64_t particle_count() const {
    if constexpr (has_particles)
      return static_cast<std::int64_t>(dem_->particles.size());
    else
      return 0;
  }
  [[nodiscard]] static const char* lattice_name() {
    if constexpr (has_fluid)
      return M::lattice::name;
    else
      return "none";
  }
  [[nodiscard]] static std::int32_t lattice_q() {
    if constexpr (has_fluid)
      return M::lattice::Q;
    else
      return 0;
  }
  void write_configuration(io::CheckpointWriter& w, std::string_view prefix) const {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    w.write(n("lattice"), std::string_view(lattice_name()));
    w.write(n("D"), std::int32_t{D});
    w.write(n("Q"), lattice_q());
    w.write(n("real"), std::string_view(io::real_type_name<T>()));
    w.write(n("real_size"), static_cast<std::int32_t>(sizeof(T)));
    w.write(n("policies"), policies());
    w.write(n("cells"), cells_text());
    w.write(n("particles"), particle_count());
    w.write(n("dt"), dt_);
  }
  void check_configuration(const io::CheckpointReader& r, std::string_view prefix) const {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    io::expect_same(r, n("lattice"), std::string_view(lattice_name()), "lattice", "solver");
    io::expect_same(r, n("D"), std::int32_t{D}, "dimension", "solver");
    io::expect_same(r, n("Q"), lattice_q(), "Q", "solver");
    io::expect_same(r, n("real"), std::string_view(io::real_type_name<T>()), "real type", "solver");
    io::expect_same(r, n("real_size"), static_cast<std::int32_t>(sizeof(T)), "sizeof(Real)",
                    "solver");
    io::expect_same(r, n("policies"), policies(), "policies", "solver");
    io::expect_same(r, n("cells"), cells_text(), "grid", "solver");
    io::expect_same(r, n("particles"), particle_count(), "particles", "solver");
    double dt = 0;
    r.read(n("dt"), dt);
    require(dt == dt_, "time step dt: the checkpoint has ", dt, " s, this solver ", dt_, " s");
  }

  void check_particles() {
    require(settings.hydrodynamic_radius_ratio > 0 && settings.hydrodynamic_radius_ratio <= 1,
            "Solver: hydrodynamic radius ratio = ", settings.hydrodynamic_radius_ratio,
            " must be in (0, 1]");
    const auto& P = dem_->particles;
    if (P.size() == 0) return;
    double rmin = INFINITY, ratio = INFINITY, rmin_free = INFINITY;
    index_t light = 0;
    bool free = false;
    for (index_t i = 0; i < P.size(); ++i) {
      const auto s = static_cast<std::size_t>(i);
      rmin = std::min(rmin, double(P.radius[s]));
      const double r = double(P.mass[s]) / (double(P.volume(i)) * units_.rho);
      if (r < ratio) ratio = r, light = i;
      if (!P.fixed(i)) free = true, rmin_free = std::min(rmin_free, double(P.radius[s]));
    }
    if constexpr (coupled && coupling::ChecksRegime<typename M::coupling>) {
      coupling::CouplingContext ctx;
      ctx.dim = D;
      ctx.tau = double(fluid_->collision().tau());
      ctx.collision = fluid_type::collision_type::name;
      ctx.limiter = limiter_of<M>::active;
      ctx.previous_solid_velocity = order::solid_velocity == SolidVelocity::previous;
      ctx.min_density_ratio = ratio;
      ctx.min_cells_per_diameter = 2 * rmin_free * settings.hydrodynamic_radius_ratio / units_.dx;
      ctx.added_mass_coefficient = settings.added_mass_coefficient;
      ctx.free_particles = free;
      ctx.allow_unstable = settings.allow_unstable_coupling;
      M::coupling::check(ctx);
    }
    const double cpd = 2 * rmin * settings.hydrodynamic_radius_ratio / units_.dx;
    if (cpd < settings.min_cells_per_diameter * (1 - 1e-9))
      warn(message("the smallest particle spans ", cpd, " cells per diameter, fewer than ",
                   settings.min_cells_per_diameter,
                   ": drag and torque lose accuracy (see docs/validation-coupling.md)"));
    const double cm = settings.added_mass_coefficient;
    require(std::isfinite(cm) && cm >= 0, "Solver: added mass coefficient = ", cm,
            " must be finite and >= 0 (0: no virtual mass; 1/2 for spheres, 1 for disks)");
    if (cm > 0) {
      const double lim =
          std::max(settings.min_density_ratio_added_mass, settings.min_density_ratio - 2 * cm);
      require(ratio >= lim, "particle ", light, " has density ratio rho_s/rho_f = ", ratio,
              ", below the stable limit ", lim,
              " of the explicit coupling with virtual mass C_m = ", cm, " (max(",
              settings.min_density_ratio_added_mass, ", ", settings.min_density_ratio,
              " - 2 C_m)); allowed range [", lim, ", inf)");
    } else {
      require(ratio >= settings.min_density_ratio, "particle ", light,
              " has density ratio rho_s/rho_f = ", ratio, ", below the stable limit ",
              settings.min_density_ratio,
              " of the explicit coupling without virtual mass; allowed range [",
              settings.min_density_ratio,
              ", inf), or set settings.added_mass_coefficient (virtual mass)");
    }
  }

  /// Virtual mass C_m ρ_f V of particle i, V the volume the fluid sees (hydrodynamic radius).
  [[nodiscard]] T added_mass(index_t i) const requires coupled {
    const auto& P = dem_->particles;
    const double rh =
        double(P.radius[static_cast<std::size_t>(i)]) * settings.hydrodynamic_radius_ratio;
    return T(settings.added_mass_coefficient * units_.rho * double(dem::body_volume<D>(rh)));
  }
  /// The integrator's inertia: m + m_a, I (1 + m_a / m) (the body's own when C_m = 0).
  void set_added_inertia() requires coupled {
    auto& P = dem_->particles;
    for (index_t i = 0; i < P.size(); ++i) {
      if (P.fixed(i)) continue;  // a fixed grain (a rough base) does not move: no inertia to add
      const auto s = static_cast<std::size_t>(i);
      const T ma = added_mass(i);
      P.set_added_inertia(i, ma, P.inertia[s] * ma / P.mass[s]);
    }
    st_.prev_v.clear(), st_.prev_w.clear();  // no acceleration history yet: a = 0 at the next step
  }

  void exchange() {
    auto& sys = *dem_;
    auto& P = sys.particles;
    const auto np = static_cast<std::size_t>(P.size());
    st_.centres.resize(np), st_.radii.resize(np), st_.velocities.resize(np), st_.omegas.resize(np);
    const double inv_dx = 1.0 / units_.dx;
    const double v_scale = units_.dt * inv_dx;
    // SolidVelocity::previous imprints the velocity at the previous step, t^(n−1), centred as
    // position Verlet has it: the mean of the half-step velocities on either side,
    // ½(v^(n−½) + v^(n−3/2)) = (x^n − x^(n−2))/2Δt with one DEM step per fluid step. The
    // half-step velocity before t^n is v − ½h F/m with the force of the last half kick (P.f, not
    // yet holding this step's load), h the DEM step; the same for the spin. At the first step
    // there is no earlier one: the current velocity.
    constexpr bool lag = order::solid_velocity == SolidVelocity::previous;
    const bool have_last = lag && st_.last_v.size() == np;
    if constexpr (lag) st_.last_v.resize(np), st_.last_w.resize(np);
    const T half = T(0.5 * dt_ / double(substeps_));
    for (std::size_t i = 0; i < np; ++i) {
      const auto ii = static_cast<index_t>(i);
      st_.centres[i] = to_lattice_position(P.position(ii));
      st_.radii[i] = T(double(P.radius[i]) * settings.hydrodynamic_radius_ratio * inv_dx);
      vec v = P.velocity(ii);
      ang w = P.omega(ii);
      // A diverged coupling shows first in the particles: stop with the step and the particle,
      // before the scheme maps a non-finite centre.
      if (!(st_.centres[i].allFinite() && v.allFinite() && w.allFinite())) [[unlikely]]
        throw StabilityError(steps_, message("particle ", i),
                             "non-finite position, velocity or spin: the coupled step diverged");
      if constexpr (lag) {
        vec vh;
        ang wh;
        for (int d = 0; d < D; ++d)
          vh[d] = P.v[std::size_t(d)][i] - half * P.inv_mass[i] * P.f[std::size_t(d)][i];
        for (int d = 0; d < dem::rot_dim<D>; ++d)
          wh[d] = P.w[std::size_t(d)][i] - half * P.inv_inertia[i] * P.t[std::size_t(d)][i];
        if (have_last) v = T(0.5) * (vh + st_.last_v[i]), w = T(0.5) * (wh + st_.last_w[i]);
        st_.last_v[i] = vh, st_.last_w[i] = wh;
      }
      st_.velocities[i] = v * T(v_scale);
      st_.omegas[i] = w * T(units_.dt);
    }
    auto& cs = *coupling_;
    cs.map(st_.centres, st_.radii, st_.velocities, st_.omegas);
    if constexpr (requires { cs.prepare(*fluid_); }) cs.prepare(*fluid_);  // bounce-back refill
    fluid_->hook() = cs.hook();
    fluid_->step();
    if constexpr (requires { cs.finish(*fluid_); }) cs.finish(*fluid_);  // bounce-back links
    if constexpr (requires { cs.reduce(); }) cs.reduce();                // PSM per-cell forces
    const T fs = T(force_scale()), ts = T(torque_scale());
    // Virtual mass: the added inertia m_a (set at initialize()) is paid back as m_a a with a the
    // particle's acceleration over the last LBM step, (v^n − v^(n−1))/Δt (zero at the first step).
    const bool vm = settings.added_mass_coefficient > 0;
    if (vm && st_.prev_v.size() != np) {
      st_.prev_v.resize(np), st_.prev_w.resize(np);
      for (std::size_t i = 0; i < np; ++i) {
        st_.prev_v[i] = P.velocity(static_cast<index_t>(i));
        st_.prev_w[i] = P.omega(static_cast<index_t>(i));
      }
    }
    const T inv_dt = T(1 / dt_);
    // The DEM's total force from its last evaluation holds the previous load; swap the load in
    // it too, so that the first half-kick of this step already uses the new one and the
    // particles receive exactly the impulse F Δt the fluid gave up (momentum to round-off).
    if constexpr (order::hydro_kick == HydroKick::full_step) {
      st_.last_f.resize(np), st_.last_t.resize(np);
      for (std::size_t d = 0; d < std::size_t(D); ++d)
        for (std::size_t i = 0; i < np; ++i) st_.last_f[i][int(d)] = P.f_ext[d][i];
      for (std::size_t d = 0; d < std::size_t(dem::rot_dim<D>); ++d)
        for (std::size_t i = 0; i < np; ++i) st_.last_t[i][int(d)] = P.t_ext[d][i];
    }
    for (std::size_t i = 0; i < np; ++i) {
      const auto ii = static_cast<index_t>(i);
      vec F = coupling_->force(ii) * fs;
      ang Mq = coupling_->torque(ii) * ts;
      if (vm) {
        const T ma = added_mass(ii);
        const vec v = P.velocity(ii);
        const ang w = P.omega(ii);
        F += ma * inv_dt * (v - st_.prev_v[i]);
        Mq += P.inertia[i] * ma / P.mass[i] * inv_dt * (w - st_.prev_w[i]);
        st_.prev_v[i] = v, st_.prev_w[i] = w;
      }
      for (int d = 0; d < D; ++d) {
        const auto sd = static_cast<std::size_t>(d);
        P.f[sd][i] += F[d] - P.f_ext[sd][i];
        P.f_ext[sd][i] = F[d];
      }
      for (int d = 0; d < dem::rot_dim<D>; ++d) {
        const auto sd = static_cast<std::size_t>(d);
        P.t[sd][i] += Mq[d] - P.t_ext[sd][i];
        P.t_ext[sd][i] = Mq[d];
      }
    }
  }

  /// HydroKick::full_step: the last step's final half kick gave v += h/2m F_h^(n−1); redo it with
  /// the new load F_h^n, so that the step's drift sees F_h^n alone (position Verlet).
  void redo_last_half_kick() requires coupled {
    auto& P = dem_->particles;
    const auto np = static_cast<std::size_t>(P.size());
    if (st_.last_f.size() != np || steps_ == 0) return;  // no previous half kick at the first step
    const T half = T(0.5 * dt_ / double(substeps_));
    for (std::size_t i = 0; i < np; ++i) {  // fixed particles have zero inverse inertia
      const T hm = half * P.inv_mass[i], hi = half * P.inv_inertia[i];
      for (std::size_t d = 0; d < std::size_t(D); ++d)
        P.v[d][i] += (P.f_ext[d][i] - st_.last_f[i][int(d)]) * hm;
      for (std::size_t d = 0; d < std::size_t(dem::rot_dim<D>); ++d)
        P.w[d][i] += (P.t_ext[d][i] - st_.last_t[i][int(d)]) * hi;
    }
  }

  double dt_ = 0;
  FluidUnits units_{};
  std::optional<units::Converter> converter_;  ///< when built from a Scene
  long substeps_ = 1;
  long steps_ = 0;
  bool ready_ = false;
  std::optional<dem_type> dem_;
  [[no_unique_address]] std::conditional_t<has_fluid, std::optional<fluid_type>, detail::Empty>
      fluid_;
  [[no_unique_address]] std::conditional_t<coupled, std::optional<coupling_type>, detail::Empty>
      coupling_;
  /// The exchange's per-particle arrays: a coupled model's only.
  struct Staging {
    std::vector<vec> centres, velocities;
    std::vector<T> radii;
    std::vector<ang> omegas;
    std::vector<vec> prev_v;  ///< virtual mass: particle velocities at the last exchange
    std::vector<ang> prev_w;
    std::vector<vec> last_v;  ///< SolidVelocity::previous: the half-step velocities before t^n
    std::vector<ang> last_w;
    std::vector<vec> last_f;  ///< HydroKick::full_step: the previous step's hydrodynamic load
    std::vector<ang> last_t;
  };
  [[no_unique_address]] std::conditional_t<coupled, Staging, detail::Empty> st_;
};

}  // namespace lbdem::solver
