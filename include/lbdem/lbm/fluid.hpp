#pragma once
// The lattice-Boltzmann fluid: populations, the fused collide-stream sweep, boundaries and the
// stability monitor, composed from compile-time policies:
//   Fluid<Lattice, Real, Collision, Streaming, Forcing, Hook, Limiter>
// Storage is structure-of-arrays f[q][cell] (cell = flat index with x fastest, see Grid), one
// aligned allocation holding Streaming::arrays copies of the Q arrays.
// One step: sweep all fluid cells (stream + collide fused, the hook in between), then fill the
// incoming populations of the boundary links for the next step, then (every k steps) check.
// Per cell: density and momentum j from the streamed populations; the forcing scheme's force F
// and equilibrium velocity; the collision (with the forcing's source, if it has one); the hook;
// the limiter; the store.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/io/state_io.hpp"
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/boundary.hpp"
#include "lbdem/lbm/boundary_copies.hpp"
#include "lbdem/lbm/collision/concept.hpp"
#include "lbdem/lbm/domain.hpp"
#include "lbdem/lbm/equilibrium.hpp"
#include "lbdem/lbm/forcing.hpp"
#include "lbdem/lbm/grid.hpp"
#include "lbdem/lbm/hook.hpp"
#include "lbdem/lbm/limiter.hpp"
#include "lbdem/lbm/monitor.hpp"
#include "lbdem/lbm/stability_scan.hpp"
#include "lbdem/lbm/streaming.hpp"
#include "lbdem/lbm/unroll.hpp"

namespace lbdem::lbm {

/// Density and velocity of one cell.
template <Real T, int D>
struct Macro {
  T rho;
  std::array<T, D> u;
};

template <lattice::Lattice L, Real T, class Collision, class Streaming = AA,
          class Forcing = NoForce, class Hook = NoHook, class Limiter = NoLimiter>
class Fluid {
  static_assert(CollisionOperator<Collision, L, T>,
                "lbdem::lbm::Fluid: Collision must be a collision operator for this lattice and "
                "real type (BGK<L,T>, TRT<L,T>, MRT<L,T> or Smagorinsky<...>)");
  static_assert(StreamingPattern<Streaming>,
                "lbdem::lbm::Fluid: Streaming must be a streaming pattern (TwoGrid or AA)");
  static_assert(ForcingScheme<Forcing, T, L::D>,
                "lbdem::lbm::Fluid: Forcing must be a forcing scheme (NoForce, GuoForce<T,D>, "
                "GuoForceField<T,D>, VelocityShiftForce<T,D>) for this real type and dimension");
  static_assert(
      !Forcing::relaxed_source ||
          requires(const T (&u)[L::D], T (&S)[L::Q]) { Forcing::template source<L>(u, u, S); },
      "lbdem::lbm::Fluid: a forcing scheme with relaxed_source = true must provide "
      "`static void source<Lattice>(const T (&u)[D], const T (&F)[D], T (&S)[Q])`");
  static_assert(!needs_single_relaxation_time<Forcing> || single_relaxation_time<Collision>,
                "lbdem::lbm::Fluid: the velocity-shift force (VelocityShiftForce) needs a "
                "single-relaxation-time collision (BGK, or Smagorinsky around BGK): TRT relaxes "
                "the shifted momentum at its odd rate and MRT not at all, so the force would be "
                "wrong; use GuoForce with TRT or MRT");
  static_assert(lbdem::lbm::Limiter<Limiter>,
                "lbdem::lbm::Fluid: Limiter must be a population limiter (NoLimiter or "
                "PopulationLimiter), with `static constexpr bool active` and a `name`");
  static_assert(CellHook<Hook, L, T>,
                "lbdem::lbm::Fluid: Hook must have `static constexpr bool active` and, when "
                "active, be callable as hook(const CellContext<L,T>&)");

 public:
  static constexpr int D = L::D;
  static constexpr int Q = L::Q;
  using lattice_type = L;
  using real_type = T;
  using collision_type = Collision;
  using streaming_type = Streaming;
  using limiter_type = Limiter;
  /// What the limiter did in a set of cells (NoTally without a limiter).
  using Tally = std::conditional_t<Limiter::active, LimiterTally<T, D>, NoTally>;

  Fluid(Domain<D> domain, Collision collision, Forcing forcing = {}, Hook hook = {})
      : domain_(std::move(domain)), collision_(collision), forcing_(forcing), hook_(hook) {
    domain_.validate();
    grid_ = Grid<D>(domain_.size);
    for (int i = 0; i < Q; ++i)
      nb_[i] = grid_.offset(L::c[i][0], L::c[i][1], D == 3 ? L::c[i][D - 1] : 0);
    build_mask_and_runs();
    const std::size_t total =
        static_cast<std::size_t>(Streaming::arrays) * Q * static_cast<std::size_t>(grid_.stride());
    data_.reset(static_cast<T*>(::operator new[](total * sizeof(T), std::align_val_t{64})));
    size_ = total;
    const BoundaryLinks links = build_links<L>(grid_, domain_, fluid_);
    for (int p = 0; p < 2; ++p) copies_.compile(links, p, grid_.stride(), nb_.data());
    initialize(1.0, {0, 0, 0});
  }

  // --- set-up -------------------------------------------------------------------------------
  /// Equilibrium at uniform density and velocity.
  void initialize(double rho, std::array<double, 3> u) {
    initialize([&](index_t, index_t, index_t) { return std::pair{rho, u}; });
  }
  /// Equilibrium from init(x, y, z) -> std::pair<double rho, std::array<double,3> u>.
  template <class Init>
  void initialize(Init&& init) {
    parity_ = 0;
    step_ = 0;
    warned_speed_ = false;
    // Background (ghosts, solids, unused slots): rest equilibrium, so that nothing is garbage.
    const index_t S = grid_.stride();
    const index_t rows = S / grid_.padded(0) + 1;
    parallel_for_work(rows, S, [&](index_t r) {
      const index_t b = r * grid_.padded(0);
      const index_t e = std::min(b + grid_.padded(0), S);
      for (int k = 0; k < Streaming::arrays * Q; ++k)
        for (index_t c = b; c < e; ++c) data_[static_cast<std::size_t>(k * S + c)] = T(L::w[k % Q]);
    });
    index_t rd[Q], wr[Q];
    Streaming::template offsets<L>(parity_, S, nb_.data(), rd, wr);
    parallel_for_work(static_cast<index_t>(runs_.size()), fluid_count_, [&](index_t r) {
      for (index_t c = runs_[static_cast<std::size_t>(r)].begin;
           c < runs_[static_cast<std::size_t>(r)].end; ++c) {
        const auto p = grid_.coords(c);
        const auto [rho, u] = init(p[0], p[1], p[2]);
        T uu[D];
        for (int a = 0; a < D; ++a) uu[a] = T(u[static_cast<std::size_t>(a)]);
        const T usq = squared_speed<L, T>(uu);
        for (int i = 0; i < Q; ++i)
          data_[static_cast<std::size_t>(rd[i] + c)] = equilibrium<L, T>(i, T(rho), uu, usq);
      }
    });
    if (monitor_.keep_last_good) save_good();
  }

  void set_monitor(const MonitorSettings& m) {
    require(m.every >= 0, "monitor interval every = ", m.every, " must be >= 0 (0 disables it)");
    require(m.max_speed > 0 && m.warn_speed > 0, "monitor speeds must be > 0, got warn ",
            m.warn_speed, " and max ", m.max_speed);
    monitor_ = m;
    if (m.keep_last_good) save_good();
  }
  [[nodiscard]] const MonitorSettings& monitor() const { return monitor_; }

  // --- time stepping ------------------------------------------------------------------------
  void step() {
    sweep();
    if constexpr (Limiter::active) {
      last_tally_ = {};
      for (const Tally& t : row_tally_) last_tally_ += t;  // in row order: deterministic
      total_tally_ += last_tally_;
    }
    parity_ = 1 - parity_;
    copies_.apply(data_.get(), parity_);
    ++step_;
    if (monitor_.every > 0 && step_ % monitor_.every == 0) check();
  }
  void run(long long steps) {
    for (long long s = 0; s < steps; ++s) step();
  }
  [[nodiscard]] long long steps() const { return step_; }

  // --- checkpoints --------------------------------------------------------------------------
  /// Writes what a run changes under `prefix`: the populations (both AA parities' slots), the
  /// parity, the step, the monitor's record (its warning flag, last speed, last good state) and
  /// the limiter's tallies, with the lattice, the real type, the policies and the grid, which
  /// load() checks. The geometry, links and masks are rebuilt by construction.
  void save(io::CheckpointWriter& w, std::string_view prefix) const {
    const auto n = [&](std::string_view s) { return io::record_name(prefix, s); };
    w.write(n("lattice"), std::string_view(L::name));
    w.write(n("real"), std::string_view(io::real_type_name<T>()));
    w.write(n("policies"), policies());
    w.write(n("cells"), cells_text());
    w.write(n("fluid_cells"), static_cast<std::int64_t>(fluid_count_));
    w.write(n("f"), std::span<const T>(data_.get(), size_));
    w.write(n("parity"), static_cast<std::int32_t>(parity_));
    w.write(n("step"), static_cast<std::int64_t>(step_));
    io::write_flag(w, n("warned_speed"), warned_speed_);
    w.write(n("max_speed"), max_speed_);
    if constexpr (Limiter::active) {
      w.write(n("limiter_last"), tally_values(last_tally_));
      w.write(n("limiter_total"), tally_values(total_tally_));
    }
    io::write_flag(w, n("has_good"), !good_.empty());
    if (!good_.empty()) {
      w.write(n("good"), std::span<const T>(good_));
      w.write(n("good_step"), static_cast<std::int64_t>(good_step_));
      w.write(n("good_parity"), static_cast<std::int32_t>(good_parity_));
    }
  }
  /// Restores a fluid built from the same inputs to the state save() wrote; refuses another
  /// lattice, real type, policy set or grid with a message naming both values.
  void load(const io::CheckpointReader& r, std::string_view prefix) {
    const auto n = [&](std::string_view s) { return io::record_name(prefix, s); };
    io::expect_same(r, n("lattice"), std::string_view(L::name), "lattice", "fluid");
    io::expect_same(r, n("real"), std::string_view(io::real_type_name<T>()), "real type", "fluid");
    io::expect_same(r, n("policies"), policies(), "fluid policies", "fluid");
    io::expect_same(r, n("cells"), cells_text(), "grid", "fluid");
    io::expect_same(r, n("fluid_cells"), static_cast<std::int64_t>(fluid_count_), "fluid cells",
                    "fluid");
    r.read(n("f"), std::span<T>(data_.get(), size_));
    std::int32_t parity = 0;
    std::int64_t step = 0;
    r.read(n("parity"), parity);
    r.read(n("step"), step);
    require(parity == 0 || parity == 1, "checkpoint fluid parity ", parity, " is not 0 or 1");
    parity_ = parity, step_ = step;
    warned_speed_ = io::read_flag(r, n("warned_speed"));
    r.read(n("max_speed"), max_speed_);
    if constexpr (Limiter::active) {
      last_tally_ = tally_from(r.read_vector<T>(n("limiter_last")));
      total_tally_ = tally_from(r.read_vector<T>(n("limiter_total")));
    }
    if (io::read_flag(r, n("has_good")) && monitor_.keep_last_good) {
      good_.resize(size_);
      r.read(n("good"), std::span<T>(good_));
      std::int64_t gs = 0;
      std::int32_t gp = 0;
      r.read(n("good_step"), gs);
      r.read(n("good_parity"), gp);
      good_step_ = gs, good_parity_ = gp;
    } else if (monitor_.keep_last_good) {
      save_good();  // the restart's state is the last one known good
    }
  }
  /// The fluid's policies as checkpoints record them: collision, streaming, limiter.
  [[nodiscard]] static std::string policies() {
    return message("collision ", Collision::name, ", streaming ", Streaming::name, ", limiter ",
                   Limiter::name);
  }

  // --- fields -------------------------------------------------------------------------------
  /// The Q populations of cell `cell` at the current time (before the next step's collision).
  void populations(index_t cell, T (&f)[Q]) const {
    for (int i = 0; i < Q; ++i) f[i] = data_[static_cast<std::size_t>(read_offset(i) + cell)];
  }
  void set_populations(index_t cell, const T (&f)[Q]) {
    for (int i = 0; i < Q; ++i) data_[static_cast<std::size_t>(read_offset(i) + cell)] = f[i];
  }
  /// Flat position (in data()) of population i of a cell is read_offset(i) + cell.
  [[nodiscard]] index_t read_offset(int i) const {
    index_t rd[Q], wr[Q];
    Streaming::template offsets<L>(parity_, grid_.stride(), nb_.data(), rd, wr);
    return rd[i];
  }
  /// Flat position of population i as the last sweep wrote it (post-collision, before streaming
  /// fixes by boundary links): last_write_offset(i) + cell. Bounce-back couplings read it.
  [[nodiscard]] index_t last_write_offset(int i) const {
    index_t rd[Q], wr[Q];
    Streaming::template offsets<L>(1 - parity_, grid_.stride(), nb_.data(), rd, wr);
    return wr[i];
  }
  [[nodiscard]] T* data() { return data_.get(); }
  [[nodiscard]] const T* data() const { return data_.get(); }
  [[nodiscard]] std::size_t data_size() const { return size_; }
  [[nodiscard]] int parity() const { return parity_; }

  [[nodiscard]] Macro<T, D> macro(index_t cell) const {
    T f[Q];
    populations(cell, f);
    Macro<T, D> m{};
    T rho = 0;
    T j[D] = {};
    for (int i = 0; i < Q; ++i) {
      rho += f[i];
      for (int a = 0; a < D; ++a) j[a] += T(L::c[i][a]) * f[i];
    }
    T F[D];
    forcing_.force(cell, F);
    m.rho = rho;
    for (int a = 0; a < D; ++a)
      m.u[static_cast<std::size_t>(a)] = (j[a] + (Forcing::active ? T(0.5) * F[a] : T(0))) / rho;
    return m;
  }
  [[nodiscard]] T density(index_t x, index_t y, index_t z = 0) const {
    return macro(grid_.cell(x, y, z)).rho;
  }
  [[nodiscard]] std::array<T, D> velocity(index_t x, index_t y, index_t z = 0) const {
    return macro(grid_.cell(x, y, z)).u;
  }
  /// Total mass sum_cells sum_i f_i over fluid cells, accumulated in long double.
  [[nodiscard]] double mass() const {
    long double m = 0;
    for (const Run& r : runs_)
      for (index_t c = r.begin; c < r.end; ++c) {
        T f[Q];
        populations(c, f);
        for (int i = 0; i < Q; ++i) m += f[i];
      }
    return static_cast<double>(m);
  }
  [[nodiscard]] bool is_fluid(index_t cell) const {
    return fluid_[static_cast<std::size_t>(cell)] != 0;
  }
  [[nodiscard]] index_t fluid_cells() const { return fluid_count_; }

  [[nodiscard]] const Grid<D>& grid() const { return grid_; }
  [[nodiscard]] const Domain<D>& domain() const { return domain_; }
  [[nodiscard]] const Collision& collision() const { return collision_; }
  [[nodiscard]] Forcing& forcing() { return forcing_; }
  [[nodiscard]] Hook& hook() { return hook_; }
  /// Whether the sweep splits its runs() statically over the threads (OpenMP's static schedule:
  /// thread t takes the t-th contiguous share), so that a coupling can give each thread work on
  /// the cells it sweeps. Hooks that classify cells or act per cell get a dynamic schedule.
  static constexpr bool static_schedule = !(ClassifiesCells<Hook> || Hook::active);
  /// Whether the sweep forks at all (it stays on one thread below serial_work_threshold cells).
  [[nodiscard]] bool sweep_forks() const { return fluid_count_ >= serial_work_threshold; }
  /// The thread that sweeps run r (an index into runs()) when `threads` threads sweep, under the
  /// static schedule.
  [[nodiscard]] int sweep_thread(index_t r, int threads) const {
    const auto n = static_cast<index_t>(runs_.size());
    if (threads <= 1 || n == 0 || !sweep_forks()) return 0;
    // OpenMP's static schedule without a chunk: the first n % T threads take one run more.
    const index_t q = n / threads, extra = n % threads;
    return static_cast<int>(r < extra * (q + 1) ? r / (q + 1) : extra + (r - extra * (q + 1)) / q);
  }
  /// Kinematic viscosity in lattice units, nu = cs^2 (tau - 1/2).
  [[nodiscard]] double viscosity() const {
    return L::cs2 * (static_cast<double>(collision_.tau()) - 0.5);
  }

  /// Contiguous x-runs of fluid cells [begin, end) (flat indices) the sweep iterates over.
  struct Run {
    index_t begin;
    index_t end;
  };
  [[nodiscard]] const std::vector<Run>& runs() const { return runs_; }

 private:
  struct Deleter {
    void operator()(T* p) const { ::operator delete[](p, std::align_val_t{64}); }
  };
  void build_mask_and_runs() {
    const auto n = grid_.sizes();
    fluid_.assign(static_cast<std::size_t>(grid_.padded_cells()), 0);
    for (index_t z = 0; z < n[2]; ++z)
      for (index_t y = 0; y < n[1]; ++y) {
        index_t start = -1;
        for (index_t x = 0; x <= n[0]; ++x) {
          const bool f = x < n[0] && !(domain_.solid && domain_.solid(x, y, z));
          if (f) {
            fluid_[static_cast<std::size_t>(grid_.cell(x, y, z))] = 1;
            ++fluid_count_;
            if (start < 0) start = x;
          } else if (start >= 0) {
            runs_.push_back({grid_.cell(start, y, z), grid_.cell(x, y, z)});
            start = -1;
          }
        }
      }
    require(fluid_count_ > 0, "the domain has no fluid cells (the solid callback covers it all)");
  }

  // clang reports operators it cannot vectorize under `omp simd` (e.g. the LES wrapper's sqrt)
  // as a failed request, at the sweep's lambda once the loop is inlined into it: a missed
  // optimization, not an error.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
  /// One fused stream-collide sweep over all fluid runs.
  void sweep() {
    index_t rd[Q], wr[Q];
    Streaming::template offsets<L>(parity_, grid_.stride(), nb_.data(), rd, wr);
    T* const base = data_.get();
    const Run* const runs = runs_.data();
    const T omega = collision_.omega();
    if constexpr (Limiter::active) row_tally_.assign(runs_.size(), Tally{});
    const auto row = [&, omega](index_t r) {
      const Tally t = sweep_row(base, runs, rd, wr, r, omega);
      if constexpr (Limiter::active) row_tally_[static_cast<std::size_t>(r)] = t;
    };
    const auto n = static_cast<index_t>(runs_.size());
    // With a coupling, rows crossed by particles cost several times a plain row (or, with
    // skipped solid nodes, less), and particles cluster (a bed, a column): a dynamic schedule
    // keeps the threads balanced.
    if constexpr (!static_schedule)
      parallel_for_dynamic(n, fluid_count_, 64, row);
    else
      parallel_for_work(n, fluid_count_, row);
  }

  /// One run r of the sweep; returns what the limiter did there.
  LBDEM_LBM_INLINE Tally sweep_row(T* base, const Run* runs, const index_t (&rd)[Q],
                                   const index_t (&wr)[Q], index_t r, T omega) {
    index_t ro[Q], wo[Q];
    for (int i = 0; i < Q; ++i) {
      ro[i] = rd[i];
      wo[i] = wr[i];
    }
    const index_t b = runs[r].begin;
    const index_t e = runs[r].end;
    Tally tally{};
    {
      if constexpr (ClassifiesCells<Hook>) {
        // Plain stretches of the run take the vectorized loop; hooked cells the scalar update
        // with the hook; skipped cells (solid nodes) are left alone.
        const std::uint8_t* kind = hook_.cell_kinds();
        if (kind == nullptr) return plain_cells(base, ro, wo, b, e, omega);
        if constexpr (VectorCellHook<Hook, L, T>) {
          // One vector loop from the first to the last non-plain cell (the hook keeps the plain
          // ones), plain loops on either side. The span is widened to whole blocks of a cache
          // line's cells counted from the run's start, so that neither it nor the plain pieces
          // end in a remainder: a sphere's chord is shorter than a vector at 8 cells per
          // diameter, and the unwidened span ran partly in its loop's epilogue.
          index_t s = first_non_plain(kind, b, e);
          index_t t = e;
          while (t > s && kind[t - 1] == 0) --t;
          if (s < t) {
            constexpr index_t block = 64 / static_cast<index_t>(sizeof(T));
            s = b + (s - b) / block * block;
            t = std::min(e, b + (t - b + block - 1) / block * block);
          }
          tally += plain_cells(base, ro, wo, b, s, omega);
          for (index_t c = s; c < t;) {  // listed cells (rare: particles in contact) cut the span
            index_t m = c;
            while (m < t && kind[m] != static_cast<std::uint8_t>(CellKind::listed)) ++m;
            tally += vector_hooked_cells(base, ro, wo, c, m, omega);
            if (m < t) tally += hooked_cell<true>(base, ro, wo, m++, omega);
            c = m;
          }
          tally += plain_cells(base, ro, wo, t, e, omega);
          return tally;
        }
        index_t c = b;
        while (c < e) {
          index_t s = first_non_plain(kind, c, e);
          tally += plain_cells(base, ro, wo, c, s, omega);
          for (; s < e && kind[s] != 0; ++s)
            if constexpr (Hook::active) {
              if (kind[s] == static_cast<std::uint8_t>(CellKind::hooked) ||
                  kind[s] == static_cast<std::uint8_t>(CellKind::listed))
                tally += hooked_cell<true>(base, ro, wo, s, omega);
              else if (kind[s] == static_cast<std::uint8_t>(CellKind::replaced))
                tally += hooked_cell<false>(base, ro, wo, s, omega);
            }
          c = s;
        }
      } else if constexpr (Hook::active) {
        for (index_t c = b; c < e; ++c) tally += update_cell<true>(base, ro, wo, c, omega);
      } else {
        tally += plain_cells(base, ro, wo, b, e, omega);
      }
    }
    return tally;
  }

  /// The first cell in [b, e) whose kind is not plain (e if none), eight kinds at a time: most
  /// rows have no or few non-plain cells.
  static index_t first_non_plain(const std::uint8_t* kind, index_t b, index_t e) {
    index_t s = b;
    for (std::uint64_t word = 0; s + 8 <= e; s += 8) {
      std::memcpy(&word, kind + s, 8);
      if (word != 0) break;
    }
    while (s < e && kind[s] == 0) ++s;
    return s;
  }

  /// The update of cells [b, e) without the hook, vectorized. Out of line and flattened, like
  /// hooked_cell: inlined into a sweep that also holds a hooked loop (PSM's vector hook), g++ ran
  /// out of inlining budget and called the collision's per-direction lambdas, Q calls per cell,
  /// so the plain loop did not vectorize (the paper's PSM at 0 % solid cost 5.5x the plain step).
  LBDEM_LBM_FLATTEN
  Tally plain_cells(T* base, const index_t (&ro)[Q], const index_t (&wo)[Q], index_t b, index_t e,
                    T omega) {
    return cell_loop<false, true, false>(base, ro, wo, b, e, omega);
  }

  /// The vectorized loop over cells [b, e) of plain_cells and vector_hooked_cells. The x loop has
  /// no loop-carried dependence (each pattern writes only slots no other cell of the sweep reads),
  /// which the compiler cannot prove through the shared base pointer. With a limiter, each cell's
  /// tally goes to a per-thread scratch row, summed after the loop in cell order: an `omp simd`
  /// reduction instead made g++ keep its partial sums in memory and ran the loop 2.5× slower.
  template <bool WithHook, bool Collide, bool VectorHook>
  LBDEM_LBM_INLINE Tally cell_loop(T* base, const index_t (&ro)[Q], const index_t (&wo)[Q],
                                   index_t b, index_t e, T omega) {
    if constexpr (Limiter::active) {
      const auto len = static_cast<std::size_t>(e - b);
      thread_local std::vector<T> scratch;
      if (scratch.size() < (D + 1) * len) scratch.resize((D + 1) * len);
      T* const cells = scratch.data();
      T* const mom = cells + len;
#pragma omp simd
      for (index_t c = b; c < e; ++c) {
        const Tally t = update_cell<WithHook, Collide, VectorHook>(base, ro, wo, c, omega);
        const auto k = static_cast<std::size_t>(c - b);
        cells[k] = t.cells;
        for (int a = 0; a < D; ++a) mom[std::size_t(a) * len + k] = t.momentum[a];
      }
      Tally t;
      for (std::size_t k = 0; k < len; ++k) t.cells += cells[k];
      for (int a = 0; a < D; ++a)
        for (std::size_t k = 0; k < len; ++k) t.momentum[a] += mom[std::size_t(a) * len + k];
      return t;
    } else {
#pragma omp simd
      for (index_t c = b; c < e; ++c)
        update_cell<WithHook, Collide, VectorHook>(base, ro, wo, c, omega);
      return {};
    }
  }

  /// Cells [b, e) with a vectorized hook (VectorCellHook), in one vector loop (out of line and
  /// flattened, as plain_cells).
  LBDEM_LBM_FLATTEN
  Tally vector_hooked_cells(T* base, const index_t (&ro)[Q], const index_t (&wo)[Q], index_t b,
                            index_t e, T omega) {
    return cell_loop<true, true, true>(base, ro, wo, b, e, omega);
  }

#if defined(__clang__)
#pragma clang diagnostic pop
#endif

  /// The update of one cell with the hook, kept out of line: inlined into the sweep, the hook
  /// (a coupling scheme's whole cell update) exhausts g++'s inlining budget and the plain
  /// vectorized loop next to it loses the collision's inlining. `flatten` inlines everything it
  /// calls: without it g++ left the collision's and the coupling's per-direction lambdas as Q
  /// separate calls per cell, which made a PSM step twice as slow (docs/performance-coupling.md).
  template <bool Collide>
  LBDEM_LBM_FLATTEN Tally hooked_cell(T* base, const index_t (&ro)[Q], const index_t (&wo)[Q],
                                      index_t c, T omega) {
    return update_cell<true, Collide>(base, ro, wo, c, omega);
  }

  /// Collide = false (CellKind::replaced): the hook gets f_post = f_pre, no collision.
  /// VectorHook: the hook's inline cell() instead of its operator() (VectorCellHook).
  template <bool WithHook, bool Collide = true, bool VectorHook = false>
  LBDEM_LBM_INLINE Tally update_cell(T* base, const index_t (&ro)[Q], const index_t (&wo)[Q],
                                     index_t c, T omega) {
    T f[Q];
    detail::unroll<Q>([&](auto i) { f[i] = base[ro[i] + c]; });
    T rho = 0;
    T j[D] = {};
    detail::unroll<Q>([&](auto i) {
      rho += f[i];
      for (int a = 0; a < D; ++a) j[a] += T(L::c[i][a]) * f[i];
    });
    T F[D] = {};
    if constexpr (Forcing::active) forcing_.force(c, F);
    const T inv = T(1) / rho;
    T u[D];
    Forcing::equilibrium_velocity(j, F, inv, tau0_, u);
    [[maybe_unused]] T pre[Q];
    // Unrolled, not a loop: g++ turns the loop into a block copy, which the vectorizer rejects.
    if constexpr (WithHook) detail::unroll<Q>([&](auto i) { pre[i] = f[i]; });
    if constexpr (Collide) {
      T S[Q];  // read by the collision only with a relaxed source
      if constexpr (Forcing::relaxed_source) Forcing::template source<L>(u, F, S);
      collision_.template collide<Forcing::relaxed_source>(f, rho, u, S, omega);
      // Collision conserves mass exactly in exact arithmetic, but the rounding of sum_i f_i^eq
      // is biased (the same values round the same way step after step), which drifts the mass
      // by ~1e-16 per step. Taking the rest population from the other Q-1 makes each cell's
      // update conserve its density to one rounding of a subtraction.
      T moving = 0;
      detail::unroll<Q - 1>([&](auto k) { moving += f[k + 1]; });
      f[0] = rho - moving;
    }
    if constexpr (VectorHook)
      hook_.cell(c, pre, f, rho, u, omega);
    else if constexpr (WithHook)
      hook_(CellContext<L, T>{c, pre, f, rho, u, F, omega});
    Tally t{};
    // the limiter reloads the incoming populations (not yet overwritten: the store follows)
    if constexpr (Limiter::active)
      t = Limiter::template limit<L, T>([&](auto i) { return base[ro[i] + c]; }, f, j);
    detail::unroll<Q>([&](auto i) { base[wo[i] + c] = f[i]; });
    return t;
  }

  [[nodiscard]] std::string cells_text() const {
    return D == 3 ? message(grid_.size(0), " x ", grid_.size(1), " x ", grid_.size(2))
                  : message(grid_.size(0), " x ", grid_.size(1));
  }
  static std::vector<T> tally_values(const Tally& t) requires Limiter::active {
    std::vector<T> v{t.cells};
    for (int a = 0; a < D; ++a) v.push_back(t.momentum[a]);
    return v;
  }
  static Tally tally_from(const std::vector<T>& v) requires Limiter::active {
    require(v.size() == std::size_t(D) + 1, "checkpoint limiter tally has ", v.size(),
            " values, expected ", D + 1);
    Tally t;
    t.cells = v[0];
    for (int a = 0; a < D; ++a) t.momentum[a] = v[std::size_t(a) + 1];
    return t;
  }

  void save_good() {
    good_.assign(data_.get(), data_.get() + size_);
    good_step_ = step_;
    good_parity_ = parity_;
  }

  void check() {
    const auto scan = scan_stability<T, D>(runs_, fluid_count_, T(monitor_.max_speed),
                                           [this](index_t c) { return macro(c); });
    if (scan.cause != Instability::none) {
      const auto p = grid_.coords(scan.bad_cell);
      const std::string place = D == 3 ? message("cell (", p[0], ", ", p[1], ", ", p[2], ")")
                                       : message("cell (", p[0], ", ", p[1], ")");
      std::string cause = describe(scan.cause, static_cast<double>(scan.value), monitor_);
      const long long bad_step = step_;
      if (monitor_.keep_last_good && !good_.empty()) {
        std::copy(good_.begin(), good_.end(), data_.get());
        step_ = good_step_;
        parity_ = good_parity_;
        cause += message(" [fields restored to step ", step_, "]");
      }
      throw StabilityError(bad_step, place,
                           cause + " (" + Collision::name +
                               ", tau = " + message(static_cast<double>(collision_.tau())) + ")");
    }
    max_speed_ = scan.max_speed;
    if (!warned_speed_ && max_speed_ > T(monitor_.warn_speed)) {
      warned_speed_ = true;
      const auto p = grid_.coords(scan.max_at);
      warn(message("lattice speed ", max_speed_, " at cell (", p[0], ", ", p[1], ", ", p[2],
                   ") exceeds ", monitor_.warn_speed, " at step ", step_,
                   ": compressibility errors grow as Ma^2; lower the velocity scale"));
    }
    if (monitor_.keep_last_good) save_good();
  }

 public:
  /// Largest lattice speed found by the last monitor check.
  [[nodiscard]] T last_max_speed() const { return max_speed_; }
  /// What the limiter did in the last step, and in all steps since construction (lattice units;
  /// only with a limiter).
  [[nodiscard]] const Tally& limiter_last() const requires Limiter::active { return last_tally_; }
  [[nodiscard]] const Tally& limiter_total() const requires Limiter::active { return total_tally_; }

 private:
  Domain<D> domain_;
  Grid<D> grid_;
  Collision collision_;
  Forcing forcing_;
  Hook hook_;
  std::array<index_t, Q> nb_{};
  std::vector<std::uint8_t> fluid_;
  index_t fluid_count_ = 0;
  std::vector<Run> runs_;
  std::unique_ptr<T[], Deleter> data_;
  std::size_t size_ = 0;
  BoundaryCopies<L, T, Streaming> copies_;  ///< the boundary links of each parity, compiled
  int parity_ = 0;
  long long step_ = 0;
  MonitorSettings monitor_{};
  bool warned_speed_ = false;
  T max_speed_ = 0;
  std::vector<T> good_;
  long long good_step_ = 0;
  int good_parity_ = 0;
  T tau0_ = collision_.tau();     ///< the base relaxation time (the velocity shift's τ₀)
  std::vector<Tally> row_tally_;  ///< per run: the limiter's tally of the last sweep
  Tally last_tally_{}, total_tally_{};
};

}  // namespace lbdem::lbm
