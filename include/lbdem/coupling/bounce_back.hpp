#pragma once
// Momentum-exchange bounce-back on moving particle surfaces (Ladd 1994, J. Fluid Mech. 271:285;
// Galilean-invariant force of Wen, Zhang, Tu, Wang & Fang 2014, J. Comput. Phys. 266:161), with
// refill of uncovered cells. The alternative to the partially saturated method when particles
// are well resolved: sharp surfaces, no solid fraction.
//
// Cells whose centre lies inside a particle are solid nodes: the fluid sweeps them as scratch,
// and nothing reads what they hold (see BounceBackHook). Every link from a fluid cell x_f to a
// solid node x_f + c_i is a halfway bounce-back link on a wall moving with
// u_w = u_p + ω × (x_b − X), x_b = x_f + c_i/2:
//     f_ī(x_f, t+1) = f_i*(x_f, t) − 2 w_i ρ_0 (c_i · u_w) / c_s²        (Ladd, ρ_0 = 1)
// The particle receives per link
//     Ladd:  F = (f_i* + f_ī − 2 w_i ρ_0) c_i                (exact momentum exchange)
//     Wen:   F = the same − (f_i* − f_ī) u_w                 (Galilean invariant)
// (the 2 w_i ρ_0 c_i terms sum to zero over a closed surface; where a particle touches a wall they
// keep the reference pressure from pressing it into the wall).
// Cells a particle newly covers give their fluid momentum Σ f_i c_i to it; cells it uncovers are
// refilled with f^eq(ρ̄, u_w), ρ̄ the mean density of their fluid neighbours, and the particle
// gives up ρ̄ u_w (Aidun, Lu & Ding 1998, J. Fluid Mech. 373:287). With the Ladd force, fluid +
// particles conserve momentum to round-off.
//
// Use per step (lattice units, cell centres at integer coordinates):
//   bb.map(centres, radii, velocities, omegas);   // solid nodes (incremental: only what moved)
//   bb.prepare(fluid);                            // refill / cover the cells that changed
//   fluid.hook() = bb.hook(); fluid.step();
//   bb.finish(fluid);                             // surface links; bb.force(p), bb.torque(p)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/coupling/scheme.hpp"
#include "lbdem/dem/vector_ops.hpp"
#include "lbdem/io/state_io.hpp"
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/equilibrium.hpp"
#include "lbdem/lbm/grid.hpp"
#include "lbdem/lbm/hook.hpp"
#include "lbdem/lbm/unroll.hpp"

namespace lbdem::coupling {

/// Ladd's momentum-exchange force, (f_i* + f_ī) c_i per link: exact momentum balance.
struct ForceLadd {
  static constexpr const char* name = "ladd";
  static constexpr bool galilean = false;
};
/// Wen et al. 2014: f_i* (c_i − u_w) − f_ī (c_ī − u_w) per link: Galilean invariant.
struct ForceWen {
  static constexpr const char* name = "wen";
  static constexpr bool galilean = true;
};

template <class F>
concept MomentumExchangeForce = requires {
  { F::name } -> std::convertible_to<const char*>;
  { F::galilean } -> std::convertible_to<bool>;
};

template <lattice::Lattice L, Real T, class Scheme>
class BounceBackCoupling;

/// The momentum-exchange bounce-back coupling as a model slot.
template <class Force = ForceWen>
requires MomentumExchangeForce<Force>
struct BounceBack {
  using force_rule = Force;
  static constexpr bool couples = true;
  static constexpr const char* name = "bounce-back";
  /// The coupling state a solver holds for this scheme.
  template <lattice::Lattice L, Real T>
  using state = BounceBackCoupling<L, T, BounceBack>;

  /// Moving particles: the smallest base τ at which every measured settling run held, and the
  /// operator that failed at every τ measured but the largest. Measured on ten Cate et al. 2002's
  /// E3 and E4 spheres at 8 and 12 cells/d (docs/validation-coupling.md, "Bounce-back with moving
  /// particles"): with BGK and MRT every run at τ ≥ 0.603 reached the floor, and runs diverged
  /// (the particle or the fluid beyond the lattice speed, within 100–2100 steps) at τ up to
  /// 0.583; with TRT 9 of 12 runs diverged, up to τ = 0.624. Fixed particles (drag arrays) run at
  /// any τ.
  static constexpr double min_tau_moving = 0.6;
  static void check(const CouplingContext& c) {
    if (!c.free_particles || c.allow_unstable) return;
    const std::string_view op = c.collision;
    require(op != "trt",
            "lbdem: bounce-back coupling with moving particles and the TRT operator diverged in 9 "
            "of 12 settling runs (ten Cate E3/E4, tau up to 0.624; docs/validation-coupling.md): "
            "use BGK or MRT with tau >= ",
            min_tau_moving, ", or a PSM scheme (or set Settings::allow_unstable_coupling)");
    require(c.tau >= min_tau_moving,
            "lbdem: bounce-back coupling with moving particles needs tau >= ", min_tau_moving,
            " (measured: settling runs diverged at tau up to 0.583, none at tau >= "
            "0.603; docs/validation-coupling.md); tau = ",
            c.tau,
            ": raise the lattice speed or the resolution's viscosity, or use a PSM scheme (or set "
            "Settings::allow_unstable_coupling to run it anyway)");
  }
};

/// The fluid's hook for bounce-back: none. The fluid sweeps the solid nodes too, as scratch, in
/// its plain vector loop: every slot a fluid cell reads from a solid node is rewritten by that
/// node's link in finish(), so what a solid node holds is never read, and whole rows keep the
/// vector loop and the plain static schedule. Skipping the solid nodes instead
/// (`BounceBackSkippingHook`, CellKind::skipped) cuts the rows into short runs: that sweep took
/// 1.06–1.32× the plain fluid step against 1.01–1.14× swept (48³, 20 % solid:
/// docs/performance-coupling.md). The fluid cells' populations are the same either
/// way (`BounceBack.SweptSolidNodesMatchSkippedOnes*`).
template <lattice::Lattice L, Real T, class Scheme>
struct BounceBackHook {
  static constexpr bool active = false;
  const BounceBackCoupling<L, T, Scheme>* state = nullptr;
};

/// The other choice: the fluid skips the solid nodes (CellKind::skipped). The same fluid cells
/// and forces; it saves the solid nodes' arithmetic but splits the rows. Use it as the fluid's
/// hook type and assign `BounceBackSkippingHook<L, T, Scheme>{&coupling}` before each step.
template <lattice::Lattice L, Real T, class Scheme>
struct BounceBackSkippingHook {
  static constexpr bool active = false;
  const BounceBackCoupling<L, T, Scheme>* state = nullptr;
  [[nodiscard]] const std::uint8_t* cell_kinds() const {
    return state ? state->cell_kinds() : nullptr;
  }
};

template <lattice::Lattice L, Real T, class Scheme>
class BounceBackCoupling {
 public:
  static constexpr int D = L::D;
  static constexpr int Q = L::Q;
  using vec = Vec<T, D>;
  using ang = dem::Ang<T, D>;
  using hook_type = BounceBackHook<L, T, Scheme>;

  /// `grid`: the fluid's grid; `periodic[a]`: whether axis a of the fluid domain is periodic.
  BounceBackCoupling(const lbm::Grid<D>& grid, std::array<bool, D> periodic)
      : grid_(grid), periodic_(periodic) {
    const auto n = static_cast<std::size_t>(grid.padded_cells());
    require(n < (std::size_t(1) << 32), "BounceBackCoupling: ", n,
            " fluid cells (with padding); links index at most 2^32");
    kinds_.assign(n, 0);
    touched_.assign(n, 0);
    owner_.assign(n, -1);
    was_owner_.assign(n, -1);
    changed_mask_.assign(n, 0);
    for (int i = 0; i < Q; ++i)
      nb_[static_cast<std::size_t>(i)] =
          grid.offset(L::c[i][0], L::c[i][1], D == 3 ? L::c[i][D - 1] : 0);
  }

  /// Incremental re-mapping (the default): a particle's solid nodes are re-marked only when it
  /// has moved farther than the distance from its sphere to the nearest lattice node since its
  /// last marking (no node can have changed side before), and its links are rebuilt only when
  /// its nodes or a neighbouring cell changed. The result is the full re-map's, up to the
  /// rounding of the branch vectors; false re-marks every particle and rebuilds every link at
  /// every map().
  void set_incremental(bool on) { incremental_ = on; }
  [[nodiscard]] bool incremental() const { return incremental_; }

  /// How the link pass shares particles among threads. `by_particle` (the default): contiguous
  /// shares of the particle index, balanced whatever the scene. `by_sweep_row`: each particle on
  /// the thread whose share of the fluid's static sweep holds its centre's row, so the lines its
  /// links write stay with the core that swept them; worth it only while the populations stay in
  /// cache between the sweep and the links (48³ at two threads: step 9–28 % shorter), since a bed
  /// in one thread's rows is then bounced by that thread alone (96³: step 20–30 % longer).
  /// Results are identical either way (docs/performance-coupling.md).
  enum class LinkThreads { by_particle, by_sweep_row };
  void set_link_threads(LinkThreads t) { link_threads_ = t; }
  [[nodiscard]] LinkThreads link_threads() const { return link_threads_; }

  /// Marks the solid nodes of the particles (lattice units; velocities in cells per step, ω in
  /// radians per step). Then prepare(fluid), the fluid step, finish(fluid). Particle p must be
  /// the same particle from one map to the next (refill uses the velocity of the particle that
  /// uncovered a cell); particles removed from the end leave fluid at rest.
  void map(std::span<const vec> centres, std::span<const T> radii, std::span<const vec> velocity,
           std::span<const ang> omega) {
    require(radii.size() == centres.size() && velocity.size() == centres.size() &&
                omega.size() == centres.size(),
            "BounceBackCoupling::map: ", centres.size(), " centres but ", radii.size(), " radii, ",
            velocity.size(), " velocities and ", omega.size(), " angular velocities");
    const std::size_t np = centres.size();
    for (std::size_t p = 0; p < np; ++p) {
      const T r = radii[p];
      require(r > T(0) && r < T(120), "BounceBackCoupling::map: particle ", p, " has radius ", r,
              " cells, must be in (0, 120)");
      require(centres[p].allFinite(), "BounceBackCoupling::map: particle ", p,
              " has a non-finite centre");
    }
    const std::size_t old = interior_.size();
    for (std::size_t p = np; p < old; ++p) release(p);  // removed particles
    interior_.resize(np);
    shell_.resize(np);
    shell_soa_.resize(np);
    near_.resize(np);
    links_.resize(np);
    base_centre_.resize(np, vec::Zero());
    mark_centre_.resize(np, vec::Zero());
    link_ref_.resize(np, {0, 0, 0});
    scratch_.resize(np);
    segments_.resize(np, {});
    moments_.resize(np);
    mark_radius_.resize(np, T(-1));  // never marked: stale
    margin_.resize(np, T(0));
    entangled_.resize(np, 0);
    relink_.resize(np, 1);
    rebuild_.resize(np, 1);
    patch_cells_.resize(np);
    centre_.assign(centres.begin(), centres.end());
    radius_.assign(radii.begin(), radii.end());
    vel_.assign(velocity.begin(), velocity.end());
    omega_.assign(omega.begin(), omega.end());
    // A particle that has moved less than its margin keeps its nodes. One that stayed within
    // `shell` of its last full marking re-tests only its shell nodes; the others are re-marked.
    stale_.clear();
    full_.clear();
    for (std::size_t p = 0; p < np; ++p) {
      if (incremental_ && radius_[p] == mark_radius_[p] && !entangled_[p] &&
          (centre_[p] - mark_centre_[p]).norm() < T(0.999) * margin_[p])
        continue;
      stale_.push_back(p);
      const bool full = !incremental_ || radius_[p] != mark_radius_[p] || entangled_[p] ||
                        (centre_[p] - base_centre_[p]).norm() >= T(0.999) * shell;
      full_.push_back(full ? 1 : 0);
    }
    for (std::size_t k = 0; k < stale_.size(); ++k)
      if (full_[k]) release(stale_[k]);
    // In index order: the lower index keeps a node inside two particles.
    for (std::size_t k = 0; k < stale_.size(); ++k)
      full_[k] ? mark(stale_[k]) : remark_shell(stale_[k]);
    forces_.assign(np, vec::Zero());
    torques_.assign(np, ang::Zero());
    remapped_ = true;
  }

  /// Before the fluid step: refills the cells uncovered since the last sweep and hands the fluid
  /// of newly covered ones to their particle (a no-op for the same geometry again; at the first
  /// step every solid node is newly covered). Before the first step it also writes the surface
  /// links from the initial populations.
  template <class Fluid>
  void prepare(Fluid& fluid) {
    check_lattice<Fluid>();
    std::fill(forces_.begin(), forces_.end(), vec::Zero());
    std::fill(torques_.begin(), torques_.end(), ang::Zero());
    T* const f = fluid.data();
    index_t rd[Q];
    for (int i = 0; i < Q; ++i) rd[i] = fluid.read_offset(i);
    const bool first = fluid.steps() == 0;
    refilled_ = 0;
    if (remapped_) {
      // Only cells whose owner differs from the last sweep's changed: a re-marked particle
      // releases and reclaims mostly the same nodes.
      std::size_t kept = 0;
      for (index_t c : changed_) {
        const auto sc = static_cast<std::size_t>(c);
        touched_[sc] = 0;
        if (owner_[sc] != was_owner_[sc]) changed_[kept++] = c;
      }
      changed_.resize(kept);
      // A changed cell changes the links of its old and new owner and of every particle with a
      // solid node next to it. Each particle also notes its share of the changed cells, for a
      // patch: its new solid nodes, and new fluid cells next to its solid nodes.
      for (index_t c : changed_) {
        const auto sc = static_cast<std::size_t>(c);
        for (std::int32_t o : {owner_[sc], was_owner_[sc]})
          if (o >= 0 && static_cast<std::size_t>(o) < relink_.size())
            relink_[static_cast<std::size_t>(o)] = 1;
        if (owner_[sc] >= 0) patch_cells_[static_cast<std::size_t>(owner_[sc])].push_back(c);
        const bool fluid_now = owner_[sc] < 0 && fluid.is_fluid(c);
        for (int i = 1; i < Q; ++i) {
          const index_t y = neighbour(c, i);
          if (y < 0 || owner_[static_cast<std::size_t>(y)] < 0) continue;
          const auto o = static_cast<std::size_t>(owner_[static_cast<std::size_t>(y)]);
          relink_[o] = 1;
          if (fluid_now && (patch_cells_[o].empty() || patch_cells_[o].back() != c))
            patch_cells_[o].push_back(c);
        }
      }
      transitions(fluid, f, rd);
      for (index_t c : changed_)
        was_owner_[static_cast<std::size_t>(c)] = owner_[static_cast<std::size_t>(c)];
      relinked_.clear();
      for (std::size_t p = 0; p < relink_.size(); ++p)
        if (relink_[p] || !incremental_) relinked_.push_back(p), relink_[p] = 0;
      // A particle that kept its marking box patches its links where cells changed; one that
      // was fully re-marked rebuilds them.
      const bool patch = incremental_ && changed_.size() <= patch_limit;
      if (patch) mark_changed(1);
      parallel_for_work(static_cast<index_t>(relinked_.size()),
                        static_cast<index_t>(relinked_.size()) * 256, [&](index_t k) {
                          const std::size_t p = relinked_[static_cast<std::size_t>(k)];
                          if (patch && !rebuild_[p])
                            patch_links(fluid, p);
                          else
                            build_links(fluid, p);
                          rebuild_[p] = 0;
                        });
      if (patch) mark_changed(0);
      for (std::size_t p : relinked_) patch_cells_[p].clear();  // every share went to one of these
      changed_.clear();
    }
    remapped_ = false;
    // Before the first sweep no sweep has sent populations into the solid nodes: the links bounce
    // the initial ones. They read and write the same step's slots there (a fluid cell between two
    // solid nodes is read by one link where the opposite link writes), so they read a copy.
    if (first) {
      assign_sweep_owners(fluid);
      const std::vector<T> initial(f, f + fluid.data_size());
      apply_links(initial.data(), f, rd, rd);
    }
  }

  /// After the fluid step: bounces the populations the sweep sent into solid nodes back into the
  /// slots the next sweep reads, and adds the link forces. force(p) and torque(p) then hold the
  /// momentum the particle received during the step.
  template <class Fluid>
  void finish(Fluid& fluid) {
    check_lattice<Fluid>();
    index_t rd[Q], wr[Q];
    for (int i = 0; i < Q; ++i) {
      rd[i] = fluid.read_offset(i);
      wr[i] = fluid.last_write_offset(i);
    }
    assign_sweep_owners(fluid);
    apply_links(fluid.data(), fluid.data(), rd, wr);
  }

  /// The marking and the links carried from step to step (incremental: what a particle keeps
  /// until it has moved far enough), so that a restart continues bit for bit; a fresh coupling
  /// would re-mark every particle and hand the fluid of every solid node to it as newly covered.
  /// Scratch (per-step lists, the sorting buffers) is left out.
  void save(io::CheckpointWriter& w, std::string_view prefix) const {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    w.write(n("cells"), static_cast<std::int64_t>(owner_.size()));
    w.write(n("particles"), static_cast<std::int64_t>(interior_.size()));
    io::write_raw(w, n("kinds"), kinds_), io::write_raw(w, n("touched"), touched_);
    io::write_raw(w, n("owner"), owner_), io::write_raw(w, n("was_owner"), was_owner_);
    io::write_raw(w, n("changed"), changed_);
    io::write_nested(w, n("interior"), interior_), io::write_nested(w, n("shell"), shell_);
    io::write_nested(w, n("near"), near_), io::write_nested(w, n("links"), links_);
    io::write_nested(w, n("patch_cells"), patch_cells_);
    std::array<std::vector<std::vector<T>>, 3> q;
    std::vector<std::vector<std::uint8_t>> inside;
    for (const ShellNodes& sn : shell_soa_) {
      for (std::size_t a = 0; a < 3; ++a) q[a].push_back(sn.q[a]);
      inside.push_back(sn.inside);
    }
    for (std::size_t a = 0; a < 3; ++a) io::write_nested(w, n(message("shell_q", a)), q[a]);
    io::write_nested(w, n("shell_inside"), inside);
    io::write_raw(w, n("base_centre"), base_centre_),
        io::write_raw(w, n("mark_centre"), mark_centre_);
    io::write_raw(w, n("link_ref"), link_ref_), io::write_raw(w, n("segments"), segments_);
    io::write_raw(w, n("moments"), moments_);
    io::write_raw(w, n("mark_radius"), mark_radius_), io::write_raw(w, n("margin"), margin_);
    io::write_raw(w, n("entangled"), entangled_), io::write_raw(w, n("relink"), relink_);
    io::write_raw(w, n("rebuild"), rebuild_);
    io::write_raw(w, n("centre"), centre_), io::write_raw(w, n("velocity"), vel_);
    io::write_raw(w, n("radius"), radius_), io::write_raw(w, n("omega"), omega_);
    io::write_raw(w, n("force"), forces_), io::write_raw(w, n("torque"), torques_);
    w.write(n("refilled"), static_cast<std::uint64_t>(refilled_));
    io::write_flag(w, n("remapped"), remapped_);
  }
  void load(const io::CheckpointReader& r, std::string_view prefix) {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    io::expect_same(r, n("cells"), static_cast<std::int64_t>(owner_.size()), "bounce-back cells",
                    "coupling");
    io::read_raw(r, n("kinds"), kinds_), io::read_raw(r, n("touched"), touched_);
    io::read_raw(r, n("owner"), owner_), io::read_raw(r, n("was_owner"), was_owner_);
    require(kinds_.size() == owner_.size() && touched_.size() == owner_.size() &&
                was_owner_.size() == owner_.size(),
            "checkpoint bounce-back cell arrays differ in length");
    io::read_raw(r, n("changed"), changed_);
    io::read_nested(r, n("interior"), interior_), io::read_nested(r, n("shell"), shell_);
    io::read_nested(r, n("near"), near_), io::read_nested(r, n("links"), links_);
    io::read_nested(r, n("patch_cells"), patch_cells_);
    std::array<std::vector<std::vector<T>>, 3> q;
    std::vector<std::vector<std::uint8_t>> inside;
    for (std::size_t a = 0; a < 3; ++a) io::read_nested(r, n(message("shell_q", a)), q[a]);
    io::read_nested(r, n("shell_inside"), inside);
    shell_soa_.resize(inside.size());
    for (std::size_t p = 0; p < inside.size(); ++p) {
      for (std::size_t a = 0; a < 3; ++a) shell_soa_[p].q[a] = std::move(q[a].at(p));
      shell_soa_[p].inside = std::move(inside[p]);
    }
    io::read_raw(r, n("base_centre"), base_centre_),
        io::read_raw(r, n("mark_centre"), mark_centre_);
    io::read_raw(r, n("link_ref"), link_ref_), io::read_raw(r, n("segments"), segments_);
    io::read_raw(r, n("moments"), moments_);
    io::read_raw(r, n("mark_radius"), mark_radius_), io::read_raw(r, n("margin"), margin_);
    io::read_raw(r, n("entangled"), entangled_), io::read_raw(r, n("relink"), relink_);
    io::read_raw(r, n("rebuild"), rebuild_);
    io::read_raw(r, n("centre"), centre_), io::read_raw(r, n("velocity"), vel_);
    io::read_raw(r, n("radius"), radius_), io::read_raw(r, n("omega"), omega_);
    io::read_raw(r, n("force"), forces_), io::read_raw(r, n("torque"), torques_);
    std::uint64_t refilled = 0;
    r.read(n("refilled"), refilled);
    refilled_ = static_cast<std::size_t>(refilled);
    remapped_ = io::read_flag(r, n("remapped"));
    const std::size_t np = interior_.size();
    require(shell_.size() == np && near_.size() == np && links_.size() == np &&
                shell_soa_.size() == np && base_centre_.size() == np && segments_.size() == np &&
                moments_.size() == np && mark_radius_.size() == np && rebuild_.size() == np,
            "checkpoint bounce-back per-particle arrays differ in length");
    scratch_.assign(np, {});
    stale_.clear(), full_.clear(), relinked_.clear();
  }

  [[nodiscard]] hook_type hook() const { return {this}; }
  /// The solid nodes as lbm::CellKind::skipped, the others plain: for BounceBackSkippingHook.
  [[nodiscard]] const std::uint8_t* cell_kinds() const { return kinds_.data(); }
  [[nodiscard]] const vec& force(index_t p) const { return forces_[static_cast<std::size_t>(p)]; }
  [[nodiscard]] const ang& torque(index_t p) const { return torques_[static_cast<std::size_t>(p)]; }
  /// Whether fluid cell `cell` (flat padded index) is a solid node of some particle.
  [[nodiscard]] bool is_solid(index_t cell) const {
    return owner_[static_cast<std::size_t>(cell)] >= 0;
  }
  /// Number of solid nodes of the current map.
  [[nodiscard]] std::size_t solid_count() const {
    std::size_t n = 0;
    for (std::size_t p = 0; p < interior_.size(); ++p) {
      const auto self = static_cast<std::int32_t>(p);
      for (index_t c : interior_[p]) n += owner_[static_cast<std::size_t>(c)] == self;
      for (const Node& q : shell_[p])
        n += q.c >= 0 && owner_[static_cast<std::size_t>(q.c)] == self;
    }
    return n;
  }
  /// The thread that bounced particle p's links in the last link pass (the one sweeping the row
  /// of its centre), or −1 when the links were split by particle index (the default
  /// LinkThreads::by_particle, one thread, a dynamic fluid schedule, or too little work to fork).
  [[nodiscard]] int sweep_owner(index_t p) const {
    return sweep_owner_.empty() ? -1 : sweep_owner_[static_cast<std::size_t>(p)];
  }
  /// Cells refilled by the last prepare().
  [[nodiscard]] std::size_t refilled() const { return refilled_; }
  /// Surface links of the current map.
  [[nodiscard]] std::size_t links() const {
    std::size_t n = 0;
    for (const auto& v : links_) n += v.size();
    return n;
  }
  /// Particles whose links the last prepare() rebuilt.
  [[nodiscard]] std::size_t relinked() const { return relinked_.size(); }
  /// The particles whose solid nodes the last map() re-marked, in index order.
  [[nodiscard]] std::span<const std::size_t> remarked() const { return stale_; }

 private:
  /// 2 w_i ρ_0 per direction: the rest state's share of a link's momentum exchange.
  static constexpr std::array<T, Q> reference_ = [] {
    std::array<T, Q> w{};
    for (int i = 0; i < Q; ++i) w[static_cast<std::size_t>(i)] = T(2 * L::w[i]);
    return w;
  }();
  /// 2 w_i / c_s² per direction (no division in the link loop).
  static constexpr std::array<T, Q> link_weight = [] {
    std::array<T, Q> w{};
    for (int i = 0; i < Q; ++i) w[static_cast<std::size_t>(i)] = T(2 * L::w[i] / L::cs2);
    return w;
  }();

  /// Half-width of the shell of nodes near a particle's surface (cells): after a full marking,
  /// only these nodes can change side until the particle has moved this far.
  static constexpr T shell = T(1);
  /// A lattice node near a particle: unwrapped coordinates and its cell (−1 outside a closed
  /// axis).
  struct Node {
    std::array<index_t, 3> q;
    index_t c;
  };
  /// One surface link of a particle, 8 bytes: the fluid cell, the direction into the solid node
  /// and the fluid cell's offset from the particle's reference node (unwrapped). Geometry only:
  /// the wall velocity and the branch vector are evaluated from the particle's current state
  /// when the link is applied, so a link stays valid for as long as the nodes around it do.
  /// Packed in one integer (bits 0–31 x, 32–39 i, 40–63 d[0..2], two's complement): one load
  /// per link, unpacked with shifts. (Vectorized with gathers and scatters, which this layout
  /// allows, the link loop measured 10 % slower than scalar: docs/performance-coupling.md.)
  struct Link {
    std::uint64_t bits;
    static Link make(std::uint32_t x, int i, const std::array<index_t, 3>& d) {
      std::uint64_t b = x | (std::uint64_t(std::uint8_t(i)) << 32);
      for (int a = 0; a < 3; ++a)
        b |= std::uint64_t(std::uint8_t(std::int8_t(d[static_cast<std::size_t>(a)])))
             << (40 + 8 * a);
      return {b};
    }
    [[nodiscard]] index_t x() const { return static_cast<index_t>(bits & 0xffffffffu); }
    [[nodiscard]] int i() const { return static_cast<int>((bits >> 32) & 0xffu); }
    /// Offset component a, sign-extended by an arithmetic shift.
    template <int a>
    [[nodiscard]] T d() const {
      return T(static_cast<std::int64_t>(bits << (16 - 8 * a)) >> 56);
    }
  };

  /// Geometric moments of one particle's links of one direction, in the offsets d from the
  /// reference node: count, Σ d, Σ d dᵀ and Σ d⊗d⊗d (the unique components, index order
  /// xx xy xz yy yz zz and xxx xxy xxz xyy xyz xzz yyy yyz yzz zzz). Built with the links; with
  /// them the link loop sums only the populations and the force and torque follow exactly.
  struct Moments {
    T n = 0;
    std::array<T, 3> d1{};
    std::array<T, 6> d2{};
    std::array<T, 10> d3{};
  };
  using vec3 = Eigen::Matrix<T, 3, 1>;
  using mat3 = Eigen::Matrix<T, 3, 3>;

  template <class Fluid>
  static void check_lattice() {
    static_assert(std::is_same_v<typename Fluid::lattice_type, L>,
                  "BounceBackCoupling: the fluid's lattice differs from the coupling's");
  }

  void touch(index_t c) {
    auto& t = touched_[static_cast<std::size_t>(c)];
    if (!t) t = 1, changed_.push_back(c);
  }

  /// Frees the solid nodes of particle p (to be re-marked, or p was removed).
  void release(std::size_t p) {
    const auto self = static_cast<std::int32_t>(p);
    auto drop = [&](index_t c) {
      if (c >= 0 && owner_[static_cast<std::size_t>(c)] == self) unclaim(c);
    };
    for (index_t c : interior_[p]) drop(c);
    for (const Node& n : shell_[p]) drop(n.c);
    interior_[p].clear();
    shell_[p].clear();
    for (auto& v : shell_soa_[p].q) v.clear();
    shell_soa_[p].inside.clear();
    near_[p].clear();  // the links stay until a node near them changes
  }

  /// Returns solid node c to the fluid.
  void unclaim(index_t c) {
    owner_[static_cast<std::size_t>(c)] = -1;
    kinds_[static_cast<std::size_t>(c)] = 0;
    touch(c);
  }

  /// Claims cell c for particle p unless a lower-indexed particle holds it; notes an overlap.
  void claim(std::size_t p, index_t c) {
    const auto sc = static_cast<std::size_t>(c);
    const auto self = static_cast<std::int32_t>(p);
    if (owner_[sc] == self) return;
    if (owner_[sc] >= 0) {  // inside two particles: the lower index holds it
      entangled_[p] = 1;    // both are fully re-marked, in index order, from now on
      entangled_[static_cast<std::size_t>(owner_[sc])] = 1;
      if (owner_[sc] < self) return;
    }
    owner_[sc] = self;
    kinds_[sc] = static_cast<std::uint8_t>(lbm::CellKind::skipped);
    touch(c);
  }

  /// Cells uncovered since the last sweep are refilled; newly covered ones give their momentum.
  template <class Fluid>
  void transitions(const Fluid& fluid, T* f, const index_t (&rd)[Q]) {
    // Newly covered cells first (their populations are still the fluid's): their fluid
    // momentum goes to the particle.
    for (index_t c : changed_) {
      const auto sc = static_cast<std::size_t>(c);
      if (was_owner_[sc] >= 0 || owner_[sc] < 0) continue;
      const std::int32_t p = owner_[sc];
      vec j = vec::Zero();
      for (int i = 0; i < Q; ++i)
        for (int a = 0; a < D; ++a) j[a] += T(L::c[i][a]) * f[rd[i] + c];
      forces_[static_cast<std::size_t>(p)] += j;
      torques_[static_cast<std::size_t>(p)] += dem::cross<T, D>(branch(p, position(c)), j);
    }
    // Uncovered cells: the equilibrium at the wall velocity and the mean density of the
    // neighbours that were fluid in the last sweep; the particle gives up that momentum.
    for (index_t c : changed_) {
      const auto sc = static_cast<std::size_t>(c);
      if (was_owner_[sc] < 0 || owner_[sc] >= 0) continue;
      const std::int32_t p = was_owner_[sc];
      // A particle removed since the last map leaves fluid at rest behind.
      const bool alive = static_cast<std::size_t>(p) < vel_.size();
      const vec uw = alive ? wall_velocity(p, position(c)) : vec::Zero();
      T rho = 0;
      int n = 0;
      for (int i = 1; i < Q; ++i) {
        const index_t y = neighbour(c, i);
        if (y < 0 || !fluid.is_fluid(y) || was_owner_[static_cast<std::size_t>(y)] >= 0) continue;
        T s = 0;
        for (int j = 0; j < Q; ++j) s += f[rd[j] + y];
        rho += s;
        ++n;
      }
      rho = n > 0 ? rho / T(n) : T(1);
      T u[D];
      for (int a = 0; a < D; ++a) u[a] = uw[a];
      const T usq = lbm::squared_speed<L, T>(u);
      for (int i = 0; i < Q; ++i) f[rd[i] + c] = lbm::equilibrium<L, T>(i, rho, u, usq);
      ++refilled_;
      if (!alive) continue;
      const vec j = rho * uw;
      forces_[static_cast<std::size_t>(p)] -= j;
      torques_[static_cast<std::size_t>(p)] -= dem::cross<T, D>(branch(p, position(c)), j);
    }
  }

  /// Changed cells above which prepare() rebuilds links instead of patching them: fast
  /// particles change most of their shell, and a rebuild is then as cheap and simpler.
  static constexpr std::size_t patch_limit = 4096;

  /// Sets (1) or clears (0) changed_mask_ on the changed cells and on their ghost images across
  /// periodic boundaries, where a link's flat x + c_i lands when its solid node is across one.
  void mark_changed(std::uint8_t v) {
    for (index_t c : changed_) {
      const auto q = grid_.coords(c);
      for (int m = 0; m < (1 << D); ++m) {
        std::array<index_t, 3> g{q[0], q[1], D == 3 ? q[2] : 0};
        bool image = true;
        for (int a = 0; a < D && image; ++a) {
          if (!(m >> a & 1)) continue;
          const auto sa = static_cast<std::size_t>(a);
          const index_t n = grid_.size(a);
          if (!periodic_[sa] || (g[sa] != 0 && g[sa] != n - 1)) image = false;
          g[sa] = g[sa] == 0 ? n : -1;
        }
        if (image)
          changed_mask_[static_cast<std::size_t>(grid_.cell(g[0], g[1], D == 3 ? g[2] : 0))] = v;
      }
    }
  }

  /// Adds (sign 1) or removes (sign −1) one link's offsets from its direction's moments. The
  /// offsets are small integers, so the moments are exact and stay so under patching.
  static void count_moments(Moments& m, const Link l, T sign) {
    const T x = l.template d<0>(), y = l.template d<1>(), z = l.template d<2>();
    m.n += sign;
    m.d1[0] += sign * x, m.d1[1] += sign * y, m.d1[2] += sign * z;
    const T xx = x * x, xy = x * y, xz = x * z, yy = y * y, yz = y * z, zz = z * z;
    m.d2[0] += sign * xx, m.d2[1] += sign * xy, m.d2[2] += sign * xz;
    m.d2[3] += sign * yy, m.d2[4] += sign * yz, m.d2[5] += sign * zz;
    m.d3[0] += sign * xx * x, m.d3[1] += sign * xx * y, m.d3[2] += sign * xx * z;
    m.d3[3] += sign * xy * y, m.d3[4] += sign * xy * z, m.d3[5] += sign * xz * z;
    m.d3[6] += sign * yy * y, m.d3[7] += sign * yy * z, m.d3[8] += sign * yz * z;
    m.d3[9] += sign * zz * z;
  }

  /// Particle p's links after the changed cells (changed_mask_) of a particle that kept its
  /// marking box: a link can only appear or vanish where its fluid cell or its solid node
  /// changed. Drops those, adds the links from and into changed cells, and re-sorts by
  /// direction. The same link set as build_links(), in another order within a direction.
  template <class Fluid>
  void patch_links(const Fluid& fluid, std::size_t p) {
    const auto self = static_cast<std::int32_t>(p);
    auto& links = links_[p];
    auto& seg = segments_[p];
    auto& mom = moments_[p];
    auto& tmp = scratch_[p];
    tmp.clear();
    for (int i = 1; i < Q; ++i)
      for (std::uint32_t k = seg[static_cast<std::size_t>(i)];
           k < seg[static_cast<std::size_t>(i) + 1]; ++k) {
        const Link l = links[k];
        const index_t x = l.x();
        if (changed_mask_[static_cast<std::size_t>(x)] ||
            changed_mask_[static_cast<std::size_t>(x + nb_[static_cast<std::size_t>(i)])])
          count_moments(mom[static_cast<std::size_t>(i)], l, T(-1));
        else
          tmp.push_back(l);
      }
    const auto& ref = link_ref_[p];
    const auto add = [&](index_t x, int i) {
      // x's offset from the reference node, the image nearest to it on periodic axes
      const auto q = grid_.coords(x);
      std::array<index_t, 3> d{0, 0, 0};
      for (int a = 0; a < D; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        index_t o = q[sa] - ref[sa];
        if (periodic_[sa]) {
          const index_t n = grid_.size(a);
          o -= n * static_cast<index_t>(std::lround(double(o) / double(n)));
        }
        d[sa] = o;
      }
      const Link l = Link::make(static_cast<std::uint32_t>(x), i, d);
      count_moments(mom[static_cast<std::size_t>(i)], l, T(1));
      tmp.push_back(l);
    };
    for (index_t c : patch_cells_[p]) {
      const auto sc = static_cast<std::size_t>(c);
      if (owner_[sc] == self) {  // a new solid node of p: links from its fluid neighbours
        for (int i = 1; i < Q; ++i) {
          const index_t x = neighbour(c, L::opposite[i]);  // x = c − c_i
          if (x < 0 || changed_mask_[static_cast<std::size_t>(x)] || !fluid.is_fluid(x) ||
              owner_[static_cast<std::size_t>(x)] >= 0)
            continue;  // a changed x adds its own links below
          add(x, i);
        }
      } else if (owner_[sc] < 0 && fluid.is_fluid(c)) {  // new fluid: links into p's nodes
        for (int i = 1; i < Q; ++i) {
          const index_t s = neighbour(c, i);
          if (s >= 0 && owner_[static_cast<std::size_t>(s)] == self) add(c, i);
        }
      }
    }
    sort_links(p);
  }

  /// Counting sort of scratch_[p] by direction into links_[p] and segments_[p].
  void sort_links(std::size_t p) {
    const auto& tmp = scratch_[p];
    std::array<std::size_t, Q + 1> start{};
    for (const Link& l : tmp) ++start[static_cast<std::size_t>(l.i()) + 1];
    for (int i = 0; i < Q; ++i)
      start[static_cast<std::size_t>(i) + 1] += start[static_cast<std::size_t>(i)];
    auto& seg = segments_[p];
    for (int i = 0; i <= Q; ++i)
      seg[static_cast<std::size_t>(i)] =
          static_cast<std::uint32_t>(start[static_cast<std::size_t>(i)]);
    auto& out = links_[p];
    out.resize(tmp.size());
    for (const Link& l : tmp) out[start[static_cast<std::size_t>(l.i())]++] = l;
  }

  /// Surface links of particle p, one per (fluid cell x, direction i with x + c_i a solid node
  /// of p), from p's nodes near its surface; sorted by direction, so that the link loop walks each
  /// direction's array upwards instead of jumping between Q arrays.
  template <class Fluid>
  void build_links(const Fluid& fluid, std::size_t p) {
    const T r = mark_radius_[p], r2 = r * r;
    const vec& X = mark_centre_[p];
    std::array<index_t, 3> ref{0, 0, 0};
    for (int a = 0; a < D; ++a)
      ref[static_cast<std::size_t>(a)] = static_cast<index_t>(std::floor(X[a]));
    link_ref_[p] = ref;
    const auto self = static_cast<std::int32_t>(p);
    auto& tmp = scratch_[p];
    tmp.clear();
    auto links_from = [&](const Node& s) {
      T d2 = 0;
      T rel[D];
      for (int a = 0; a < D; ++a) {
        rel[a] = T(s.q[static_cast<std::size_t>(a)]) - X[a];
        d2 += rel[a] * rel[a];
      }
      // Only p's solid nodes start links: inside the sphere (arithmetic) and held by p.
      if (d2 >= r2 || s.c < 0 || owner_[static_cast<std::size_t>(s.c)] != self) return;
      for (int i = 1; i < Q; ++i) {
        // |x − X|² = |s − X|² − 2 c_i·(s − X) + |c_i|²: most neighbours are inside the same
        // sphere (so solid), rejected without touching memory.
        T cr = 0, cc = 0;
        for (int a = 0; a < D; ++a) {
          cr += T(L::c[i][a]) * rel[a];
          cc += T(L::c[i][a] * L::c[i][a]);
        }
        if (d2 - T(2) * cr + cc < r2) continue;
        std::array<index_t, 3> q = s.q;  // x = s − c_i, so that c_i points x → s
        for (int a = 0; a < D; ++a) q[static_cast<std::size_t>(a)] -= L::c[i][a];
        const index_t x = wrap(q);
        if (x < 0 || !fluid.is_fluid(x) || owner_[static_cast<std::size_t>(x)] >= 0) continue;
        std::array<index_t, 3> d{0, 0, 0};
        for (int a = 0; a < D; ++a)
          d[static_cast<std::size_t>(a)] =
              q[static_cast<std::size_t>(a)] - ref[static_cast<std::size_t>(a)];
        tmp.push_back(Link::make(static_cast<std::uint32_t>(x), i, d));
      }
    };
    for (const Node& s : near_[p]) links_from(s);
    for (const Node& s : shell_[p]) links_from(s);
    // Sorted by direction (stable: box order within a direction).
    sort_links(p);
    auto& mom = moments_[p];
    mom.fill(Moments{});
    for (const Link& l : tmp) count_moments(mom[static_cast<std::size_t>(l.i())], l, T(1));
  }

  static vec3 cross3(const vec3& a, const vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static mat3 second(const Moments& m) {
    mat3 s;
    s << m.d2[0], m.d2[1], m.d2[2], m.d2[1], m.d2[3], m.d2[4], m.d2[2], m.d2[4], m.d2[5];
    return s;
  }
  /// Σ_l A_l d_j d_k d_l: the third moment contracted with A.
  static mat3 third(const Moments& m, const vec3& A) {
    const auto& t = m.d3;
    mat3 s;
    s(0, 0) = t[0] * A[0] + t[1] * A[1] + t[2] * A[2];
    s(0, 1) = t[1] * A[0] + t[3] * A[1] + t[4] * A[2];
    s(0, 2) = t[2] * A[0] + t[4] * A[1] + t[5] * A[2];
    s(1, 1) = t[3] * A[0] + t[6] * A[1] + t[7] * A[2];
    s(1, 2) = t[4] * A[0] + t[7] * A[1] + t[8] * A[2];
    s(2, 2) = t[5] * A[0] + t[8] * A[1] + t[9] * A[2];
    s(1, 0) = s(0, 1), s(2, 0) = s(0, 2), s(2, 1) = s(1, 2);
    return s;
  }

  /// The links [k0, k1) of one particle, all of direction i: bounces in[from + x] into
  /// f[to + x]. The wall velocity is linear in the offset d, c_i · u_w = A0 + A · d with
  /// A = c_i × ω, so the loop is a few operations per link; it returns Σ f_i* and Σ f_i* d,
  /// from which (with the moments) the force and torque follow.
  static constexpr std::uint32_t prefetch_distance = 16;
  template <int i>
  static void bounce_direction(const T* in, T* f, const Link* links, std::uint32_t k0,
                               std::uint32_t k1, index_t from, index_t to, T A0, const vec3& A,
                               T (&sums)[4]) {
    constexpr T weight = link_weight[static_cast<std::size_t>(i)];
    const T b0 = weight * A0, bx = weight * A[0], by = weight * A[1], bz = weight * A[2];
    T s = 0, sx = 0, sy = 0, sz = 0;
    for (std::uint32_t k = k0; k < k1; ++k) {
#if defined(__GNUC__) || defined(__clang__)
      if (k + prefetch_distance < k1) {
        const index_t y = links[k + prefetch_distance].x();
        __builtin_prefetch(in + from + y, 0);
        __builtin_prefetch(f + to + y, 1);
      }
#endif
      const Link l = links[k];
      const index_t x = l.x();
      const T dx = l.template d<0>(), dy = l.template d<1>(), dz = l.template d<2>();
      const T out = in[from + x];
      f[to + x] = out - (b0 + bx * dx + by * dy + bz * dz);
      s += out, sx += out * dx, sy += out * dy, sz += out * dz;
    }
    sums[0] = s, sums[1] = sx, sums[2] = sy, sums[3] = sz;
  }

  /// Each link's outgoing population i (at src[i] + x of `in`) bounced into the slot x reads
  /// from direction −c_i (at rd[ī] + x of f), and the link force on the particle. Particles in
  /// parallel: every link writes its own slot, and after a sweep (src the slots it wrote) no link
  /// reads a slot another writes, so in may be f; before the first sweep (src = rd) it must not.
  ///
  /// Per link, with a = d + o the branch vector (o = ref − X + c_i/2), u_w = v + ω × a,
  /// cu = c_i · u_w, in = out − w cu (w = 2 w_i/c_s²):
  ///   Ladd: g = (out + in − 2 w_i ρ_0) c_i;   Wen: g −= (out − in) u_w = w cu u_w;
  ///   F = Σ g, M = Σ a × g.
  /// Summed over a direction's links these are polynomials in d, of degree 3 at most, whose
  /// coefficients are Σ out, Σ out d and the geometric moments: the same sums, exactly, with a
  /// few operations per link instead of some fifty.
  void apply_links(const T* in, T* f, const index_t (&rd)[Q], const index_t (&src)[Q]) {
    const auto np = static_cast<index_t>(links_.size());
    const auto body = [&](index_t pi) {
      const auto p = static_cast<std::size_t>(pi);
      // Branch vectors from the reference node: d + c_i/2 + (ref − X), the minimum image of
      // ref − X on periodic axes (the DEM wraps centres; the links keep their frame).
      vec3 offset = vec3::Zero(), v = vec3::Zero(), w = vec3::Zero();
      for (int a = 0; a < D; ++a) {
        T o = T(link_ref_[p][static_cast<std::size_t>(a)]) - centre_[p][a];
        if (periodic_[static_cast<std::size_t>(a)]) {
          const T n = T(grid_.size(a));
          o -= n * std::nearbyint(o / n);
        }
        offset[a] = o;
        v[a] = vel_[p][a];
      }
      if constexpr (D == 3)
        w = omega_[p];
      else
        w[2] = omega_[p][0];
      vec3 F = vec3::Zero(), M = vec3::Zero();
      const Link* links = links_[p].data();
      const auto& seg = segments_[p];
      const auto& mom = moments_[p];
      // One direction at a time, with its lattice constants known at compile time.
      lbm::detail::unroll<Q>([&](auto ic) {
        constexpr int i = ic;
        if constexpr (i > 0) {
          const std::uint32_t k0 = seg[static_cast<std::size_t>(i)];
          const std::uint32_t k1 = seg[static_cast<std::size_t>(i) + 1];
          if (k0 == k1) return;
          constexpr T weight = link_weight[static_cast<std::size_t>(i)];
          constexpr T gauge = reference_[static_cast<std::size_t>(i)];
          const vec3 c(T(L::c[i][0]), T(L::c[i][1]), T(D == 3 ? L::c[i][D - 1] : 0));
          const vec3 o = offset + T(0.5) * c;
          const vec3 A = cross3(c, w);
          const T A0 = c.dot(v) + o.dot(A);
          T sums[4];
          bounce_direction<i>(in, f, links, k0, k1, src[i], rd[L::opposite[i]], A0, A, sums);
          const Moments& m = mom[static_cast<std::size_t>(i)];
          const vec3 d1(m.d1[0], m.d1[1], m.d1[2]);
          const mat3 d2 = second(m);
          // Σ cu, Σ cu d, Σ cu a
          const T scu = m.n * A0 + A.dot(d1);
          const vec3 scud = A0 * d1 + d2 * A;
          const vec3 scua = scud + o * scu;
          // Σ sum and Σ sum a, sum = out + in − gauge = 2 out − w cu − gauge
          const T ssum = T(2) * sums[0] - weight * scu - m.n * gauge;
          const vec3 ssumd = T(2) * vec3(sums[1], sums[2], sums[3]) - weight * scud - gauge * d1;
          const vec3 ssuma = ssumd + o * ssum;
          F += ssum * c;
          M += cross3(ssuma, c);
          if constexpr (Scheme::force_rule::galilean) {
            // Σ w cu u_w = w (v Σcu + ω × Σ cu a);
            // Σ w cu a × u_w = w ((Σ cu a) × v + ω tr T − T ω), T = Σ cu a aᵀ
            const mat3 scudd = A0 * d2 + third(m, A);
            const mat3 t =
                scudd + scud * o.transpose() + o * scud.transpose() + scu * (o * o.transpose());
            F -= weight * (v * scu + cross3(w, scua));
            M -= weight * (cross3(scua, v) + w * t.trace() - t * w);
          }
        }
      });
      for (int a = 0; a < D; ++a) forces_[p][a] += F[a];
      if constexpr (D == 3)
        torques_[p] += M;
      else
        torques_[p][0] += M[2];
    };
    links_by_sweep_owner(np, body);
  }

  /// With LinkThreads::by_sweep_row: which thread bounces each particle's links, the one whose
  /// share of the fluid's static schedule over its runs (x-rows; Fluid::sweep_thread) holds the
  /// particle's centre. Otherwise none (the pass splits by particle index).
  template <class Fluid>
  void assign_sweep_owners(const Fluid& fluid) {
    const auto np = links_.size();
    sweep_owner_.clear();
    // Only the static schedule has an owner per row; with cells classified (the skipping hook)
    // the fluid balances its rows dynamically, and the links are split by particle index.
    if constexpr (!Fluid::static_schedule) return;
    if (link_threads_ != LinkThreads::by_sweep_row) return;
    const int nt = thread_count();
    const auto& runs = fluid.runs();
    const auto nr = static_cast<index_t>(runs.size());
    if (nt <= 1 || nr == 0 || !fluid.sweep_forks()) return;
    sweep_owner_.assign(np, 0);
    for (std::size_t p = 0; p < np; ++p) {
      std::array<index_t, 3> g{0, 0, 0};
      for (int a = 0; a < D; ++a) {
        const index_t n = grid_.size(a);
        index_t k = static_cast<index_t>(std::floor(centre_[p][a]));
        k = periodic_[static_cast<std::size_t>(a)] ? ((k % n) + n) % n
                                                   : std::clamp<index_t>(k, 0, n - 1);
        g[static_cast<std::size_t>(a)] = k;
      }
      const index_t c = grid_.cell(g[0], g[1], g[2]);
      // the last run that starts at or before the centre's cell
      const auto it = std::upper_bound(runs.begin(), runs.end(), c,
                                       [](index_t v, const auto& r) { return v < r.begin; });
      const index_t r = it == runs.begin() ? 0 : static_cast<index_t>(it - runs.begin()) - 1;
      sweep_owner_[p] = fluid.sweep_thread(r, nt);
    }
  }

  /// body(p) for every particle, on the thread assign_sweep_owners() chose for it (split by
  /// index when it chose none).
  template <class Body>
  void links_by_sweep_owner(index_t np, Body&& body) {
#if defined(_OPENMP)
    if (thread_count() > 1 && np * 512 >= serial_work_threshold &&
        sweep_owner_.size() == static_cast<std::size_t>(np)) {
#pragma omp parallel
      {
        const int t = omp_get_thread_num();
        for (index_t pi = 0; pi < np; ++pi)
          if (sweep_owner_[static_cast<std::size_t>(pi)] == t) body(pi);
      }
      return;
    }
#endif
    parallel_for_work(np, np * 512, body);
  }

  /// Full marking of particle p: its solid nodes are the cells whose centre is strictly inside
  /// the sphere. Nodes deeper than `shell` are kept as interior, those within `shell` of the
  /// surface as the shell, which remark_shell() re-tests. The margin is the smallest distance
  /// from a shell node to the sphere: the particle may move that far before any node changes
  /// side.
  void mark(std::size_t p) {
    const vec& x = centre_[p];
    const T r = radius_[p];
    base_centre_[p] = mark_centre_[p] = x;
    mark_radius_[p] = r;
    entangled_[p] = 0;
    rebuild_[p] = 1;
    std::array<index_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
    for (int a = 0; a < D; ++a) {
      lo[static_cast<std::size_t>(a)] = static_cast<index_t>(std::ceil(x[a] - r - shell));
      hi[static_cast<std::size_t>(a)] = static_cast<index_t>(std::floor(x[a] + r + shell));
    }
    const T r2 = r * r;
    const T in = std::max(r - shell, T(0)), out = r + shell;
    // Links start from solid nodes within √D of the surface; the particle moves up to `shell`.
    const T near = std::max(r - std::sqrt(T(D)) - shell, T(0));
    const T in2 = in * in, out2 = out * out, near2 = near * near;
    T margin = shell;
    for (index_t k = lo[2]; k <= hi[2]; ++k)
      for (index_t j = lo[1]; j <= hi[1]; ++j)
        for (index_t i = lo[0]; i <= hi[0]; ++i) {
          const std::array<index_t, 3> q{i, j, k};
          T d2 = 0;
          for (int a = 0; a < D; ++a) {
            const T d = T(q[static_cast<std::size_t>(a)]) - x[a];
            d2 += d * d;
          }
          if (d2 >= out2) continue;
          const index_t c = wrap(q);
          if (d2 < in2) {  // interior: solid for as long as the particle stays within `shell`
            if (c < 0) continue;
            interior_[p].push_back(c);
            if (d2 >= near2) near_[p].push_back({q, c});
            claim(p, c);
            continue;
          }
          shell_[p].push_back({q, c});
          auto& sh = shell_soa_[p];
          for (int a = 0; a < 3; ++a)
            sh.q[static_cast<std::size_t>(a)].push_back(T(q[static_cast<std::size_t>(a)]));
          sh.inside.push_back(c >= 0 && d2 < r2 ? 1 : 0);
          margin = std::min(margin, std::abs(std::sqrt(d2) - r));
          if (c >= 0 && d2 < r2) claim(p, c);
        }
    margin_[p] = margin;
  }

  /// Re-tests the shell nodes of particle p at its current centre (it has moved past its
  /// margin but stayed within `shell` of its full marking).
  // clang 14 reports the distance loop's `omp simd` as a failed request (it does not vectorize
  // the mixed byte / double loop): a missed optimization, not an error.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
  void remark_shell(std::size_t p) {
    const vec& x = centre_[p];
    const T r = radius_[p], r2 = r * r;
    const auto self = static_cast<std::int32_t>(p);
    mark_centre_[p] = x;
    auto& sh = shell_soa_[p];
    const std::size_t n = sh.inside.size();
    const T* qx = sh.q[0].data();
    const T* qy = sh.q[1].data();
    const T* qz = sh.q[2].data();
    const T x0 = x[0], x1 = x[1], x2 = D == 3 ? x[D - 1] : T(0);
    side_.resize(n);
    dist2_.resize(n);
    std::uint8_t* const now = side_.data();
    T* const d2s = dist2_.data();
    // Distances first, in a vector loop without square roots (std::sqrt's errno keeps g++ from
    // vectorizing it); then only the nodes that changed side touch the cells.
    T e_min = std::numeric_limits<T>::max();
#pragma omp simd reduction(min : e_min)
    for (std::size_t k = 0; k < n; ++k) {
      const T dx = qx[k] - x0, dy = qy[k] - x1, dz = qz[k] - x2;
      const T d2 = dx * dx + dy * dy + dz * dz;
      d2s[k] = d2;
      e_min = std::min(e_min, std::abs(d2 - r2));
      now[k] = d2 < r2 ? 1 : 0;
    }
    // The margin min |d − r| = min |d² − r²| / (d + r), with d + r within (2r − 2 shell,
    // 2r + 2 shell) for shell nodes of a particle within `shell` of its marking: only nodes
    // with |d² − r²| below e_min times the ratio of those bounds can hold it.
    T margin = shell - (x - base_centre_[p]).norm();
    const T lo = T(2) * r - T(2) * shell, hi = T(2) * r + T(2) * shell;
    const T cut = lo > T(0) ? e_min * hi / lo : std::numeric_limits<T>::max();
    for (std::size_t k = 0; k < n; ++k)
      if (std::abs(d2s[k] - r2) <= cut) margin = std::min(margin, std::abs(std::sqrt(d2s[k]) - r));
    for (std::size_t k = 0; k < n; ++k) {
      if (now[k] == sh.inside[k]) continue;
      sh.inside[k] = now[k];
      const index_t c = shell_[p][k].c;
      if (c < 0) continue;
      if (now[k]) {
        claim(p, c);
      } else if (owner_[static_cast<std::size_t>(c)] == self) {
        unclaim(c);
      }
    }
    margin_[p] = margin;
  }
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

  /// Flat padded index of interior cell q after periodic wrapping, −1 outside a closed axis.
  [[nodiscard]] index_t wrap(std::array<index_t, 3> q) const {
    for (int a = 0; a < D; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      const index_t n = grid_.size(a);
      if (periodic_[sa]) {
        if (q[sa] < 0 || q[sa] >= n) q[sa] = ((q[sa] % n) + n) % n;
      } else if (q[sa] < 0 || q[sa] >= n) {
        return -1;
      }
    }
    return grid_.cell(q[0], q[1], D == 3 ? q[2] : 0);
  }
  [[nodiscard]] index_t neighbour(index_t c, int i) const {
    const auto x = grid_.coords(c);
    return wrap({x[0] + L::c[i][0], x[1] + L::c[i][1], D == 3 ? x[2] + L::c[i][D - 1] : 0});
  }
  [[nodiscard]] vec position(index_t c) const {
    const auto x = grid_.coords(c);
    vec r;
    for (int a = 0; a < D; ++a) r[a] = T(x[static_cast<std::size_t>(a)]);
    return r;
  }
  /// x − X_p with the minimum image on periodic axes.
  [[nodiscard]] vec branch(std::int32_t p, const vec& x) const {
    vec r = x - centre_[static_cast<std::size_t>(p)];
    for (int a = 0; a < D; ++a)
      if (periodic_[static_cast<std::size_t>(a)]) {
        const T n = T(grid_.size(a));
        r[a] -= n * std::nearbyint(r[a] / n);
      }
    return r;
  }
  [[nodiscard]] vec wall_velocity(std::int32_t p, const vec& x) const {
    const auto sp = static_cast<std::size_t>(p);
    return vel_[sp] + dem::cross<T, D>(omega_[sp], branch(p, x));
  }
  lbm::Grid<D> grid_;
  std::array<bool, D> periodic_;
  bool incremental_ = true;
  LinkThreads link_threads_ = LinkThreads::by_particle;
  std::vector<std::uint8_t> kinds_, touched_;
  std::vector<std::int32_t> owner_, was_owner_;  ///< per cell: now, and at the last sweep
  std::vector<index_t> changed_;                 ///< cells whose owner changed since the sweep
  // Per particle.
  std::vector<std::vector<index_t>> interior_;  ///< nodes deeper than `shell` at the full marking
  std::vector<std::vector<Node>> shell_;        ///< nodes within `shell` of the surface
  std::vector<std::vector<Node>> near_;         ///< interior nodes links may start from
  /// The shell nodes' coordinates (structure of arrays, z = 0 in 2D) and whether each is inside
  /// the sphere at the last marking: remark_shell() computes distances in a vector loop.
  struct ShellNodes {
    std::array<std::vector<T>, 3> q;
    std::vector<std::uint8_t> inside;
  };
  std::vector<ShellNodes> shell_soa_;
  std::vector<std::uint8_t> side_;  ///< scratch: inside now, per shell node
  std::vector<T> dist2_;            ///< scratch: squared distance, per shell node
  std::vector<std::vector<Link>> links_;
  std::vector<vec> base_centre_, mark_centre_;
  std::vector<int> sweep_owner_;                  ///< the thread that bounces each particle's links
  std::vector<std::array<index_t, 3>> link_ref_;  ///< the node links are counted from
  std::vector<std::vector<Link>> scratch_;        ///< per particle: links before sorting
  std::vector<std::array<std::uint32_t, Q + 1>> segments_;  ///< per particle: links by direction
  std::vector<std::array<Moments, Q>> moments_;             ///< per particle and direction
  std::vector<T> mark_radius_, margin_;
  std::vector<std::uint8_t> entangled_, relink_;
  std::vector<std::uint8_t> rebuild_;              ///< fully marked since its links were built
  std::vector<std::vector<index_t>> patch_cells_;  ///< per particle: changed cells it patches
  std::vector<std::uint8_t> changed_mask_;  ///< per padded cell (ghost images too): changed now
  std::array<index_t, Q> nb_{};             ///< flat offset of c_i
  std::vector<std::size_t> stale_, relinked_;
  std::vector<std::uint8_t> full_;
  std::vector<vec> centre_, vel_, forces_;
  std::vector<T> radius_;
  std::vector<ang> omega_, torques_;
  std::size_t refilled_ = 0;
  bool remapped_ = false;
};

}  // namespace lbdem::coupling
