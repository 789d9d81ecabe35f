#pragma once
// In-run coarse graining for the column-collapse study (Ge et al., arXiv 2408.13730): every
// Δt_CG (default 0.01 s, the experiments' 100 frames per second) the DEM state is coarse-grained
// straight from its arrays (solver/cg_views.hpp) on the study's RVE grid (cg/study/scene.hpp: cubes
// of side ℓ = 0.9 cm, each node's RVE the 2 × 2 cubes around it, over the x–z plane of a 3D slab
// averaged across its width, or the x–y plane of 2D disks), with the rheology fields.
//
//   solver::CgRecorder<double, D> cg(solver::collapse_scene(scene, system.domain()), options);
//   for (...) { system.step(dt); cg.record(t, system); }   // it decides when to sample
//   cg.finish();
//
// Writes to options.out:
//   recorder.json          the scene, grid, probes, rheology inputs and stage rule (for
//                          `lbdem-cg study`), rewritten with the frame count by finish()
//   fields.cgs             every field of every RVE per frame (cg/study/series_file.hpp)
//   fields.pvd, fields_NNNNN.vti   the same as VTK images (if options.vti; every vti_every frame)
//   probe_<NAME>.csv, stages.csv   by finish(): the probes' time series with each sample's stage
//                                  and the fast-flow span of every RVE (cg/study/output.hpp)
// save()/load() carry the frames so far through a driver's checkpoint: a restarted run's
// recorder continues the series in the same folder as if the run had not stopped.
// The velocity gradient is that of the width-averaged field (its y derivative is 0, periodic slab
// or side walls alike). Parts of grains below the base (a rough base) are not counted.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "lbdem/cg/coarse_grain.hpp"
#include "lbdem/cg/output.hpp"
#include "lbdem/cg/study/output.hpp"
#include "lbdem/cg/study/scene.hpp"
#include "lbdem/cg/study/series_file.hpp"
#include "lbdem/cg/study/stages.hpp"
#include "lbdem/dem/domain.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/io/state_io.hpp"
#include "lbdem/io/vtk.hpp"
#include "lbdem/scenes/column_collapse.hpp"
#include "lbdem/solver/cg_views.hpp"

namespace lbdem::solver {

struct CgRecorderOptions {
  std::filesystem::path out = "cg";  ///< output folder (created)
  double interval = 0.01;            ///< Δt_CG, time between frames (s: 100 fps)
  double t_start = 0;                ///< time of the first frame
  cg::study::GridOptions grid;       ///< ℓ = 0.009 m, block 2 (the paper's four cubes)
  std::vector<std::string> probes;   ///< "NAME:x,z" (x in L_i, z in H_i); empty: C1–C7
  cg::RheologyParams rheology;       ///< η_f, ρ_s, d (0: from the data), G_Y, G_0
  int stage_window = 5;              ///< running-median length of the stage rule (samples)
  bool vti = true;                   ///< also write the .vti series
  int vti_every = 1;                 ///< every k-th frame as .vti

  void validate() const {
    require(std::isfinite(interval) && interval > 0, "solver::CgRecorder: interval ", interval,
            " must be finite and > 0");
    require(std::isfinite(t_start), "solver::CgRecorder: t_start ", t_start, " must be finite");
    require(vti_every >= 1, "solver::CgRecorder: vti_every ", vti_every, " must be >= 1");
    rheology.validate();
  }
};

/// The study scene of a dem column collapse: its column, tank, base and slab width.
template <Real T, int D>
cg::study::CollapseScene collapse_scene(const dem::ColumnCollapse<T>& c,
                                        const dem::Domain<T, D>& domain) {
  cg::study::CollapseScene s;
  s.column_length = double(c.column_length);
  s.column_height = double(c.column_height());
  s.tank_length = double(c.tank_length);
  s.base = double(c.base_level());
  if constexpr (D == 3) {
    s.width = double(domain.hi[1] - domain.lo[1]);
    s.periodic_width = domain.periodic[1];
  }
  return s;
}

template <Real T, int D>
class CgRecorder {
  using Coords = std::conditional_t<D == 2, cg::XY2, cg::XZ>;
  using Engine = cg::CoarseGrain<T, D, Coords, cg::Box, cg::StandardFields>;

 public:
  CgRecorder(const cg::study::CollapseScene& scene, CgRecorderOptions opt)
      : opt_(std::move(opt)),
        grid_(cg::study::StudyGrid<D>::make(scene, opt_.grid)),
        engine_(grid_.cells.lo, grid_.cells.hi, opt_.grid.cell) {
    opt_.validate();
    opt_.rheology.unresolved_gradient = cg::UnresolvedGradient::zero;  // the width average's
    engine_.set_periodic(grid_.cells.periodic);
    nodes_.grid = grid_.nodes;
    run_.dim = D;
    run_.scene = scene;
    run_.grid = opt_.grid;
    run_.interval = opt_.interval;
    run_.t_start = opt_.t_start;
    run_.rheology = opt_.rheology;
    run_.stages = {opt_.rheology.G_0, opt_.stage_window};
    run_.stages.validate();
    if (opt_.probes.empty()) {
      run_.probes = cg::study::default_probes();
    } else {
      for (const auto& spec : opt_.probes) run_.probes.push_back(cg::study::parse_probe(spec));
    }
    for (const auto& p : run_.probes) {
      cg::study::ProbeSeries s;
      s.probe = p;
      s.node = grid_.node_of(p);
      s.x = grid_.x(s.node), s.z = grid_.z(s.node);
      probes_.push_back(std::move(s));
    }
    std::filesystem::create_directories(opt_.out);
    io::write_json(opt_.out / "recorder.json", run_.to_json());
    if (opt_.vti) pvd_.emplace(opt_.out / "fields.pvd");
  }
  CgRecorder(const CgRecorder&) = delete;
  CgRecorder& operator=(const CgRecorder&) = delete;
  ~CgRecorder() {
    try {
      finish();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "lbdem: solver::CgRecorder: finish() failed: %s\n", e.what());
    }
  }

  /// Call every step with the time t (e.g. since the gate opened): samples when a frame is due
  /// (the first step at or after t_start + k Δt_CG). Returns whether it sampled.
  template <class Sys>
  bool record(double t, const Sys& system) {
    require(!finished_, "solver::CgRecorder: record() after finish()");
    if (t < next_time() - 1e-9 * opt_.interval) return false;
    sample(t, system);
    // The next frame is the first of the grid t_start + k Δt after t (steps longer than Δt skip).
    while (next_time() <= t + 1e-9 * opt_.interval) ++due_;
    return true;
  }

  /// Writes the probes' series with their stages, the stage table and the frame count.
  void finish() {
    if (finished_) return;
    finished_ = true;
    if (writer_) writer_->close();
    run_.frames = frames();
    io::write_json(opt_.out / "recorder.json", run_.to_json());
    if (times_.empty()) return;
    const auto n = static_cast<std::size_t>(grid_.nodes.size());
    std::vector<cg::study::StageSpan> spans(n);
    std::vector<double> g(times_.size());
    std::vector<std::uint8_t> def(times_.size());
    for (std::size_t c = 0; c < n; ++c) {
      for (std::size_t k = 0; k < times_.size(); ++k)
        g[k] = G_[k * n + c], def[k] = G_defined_[k * n + c];
      spans[c] = cg::study::stages(g, def, run_.stages);
    }
    cg::study::write_stages_csv(opt_.out / "stages.csv", grid_, spans, times_);
    for (const auto& p : probes_)
      cg::study::write_probe_csv(opt_.out / ("probe_" + p.probe.name + ".csv"), p,
                                 spans[static_cast<std::size_t>(p.node)]);
  }

  /// The frames so far (times, G per RVE, the probes' samples), the next frame's index and the
  /// series file's length, for a checkpoint.
  void save(io::CheckpointWriter& w, std::string_view prefix) const {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    w.write(n("interval"), opt_.interval);
    w.write(n("t_start"), opt_.t_start);
    w.write(n("rves"), static_cast<std::int64_t>(grid_.nodes.size()));
    w.write(n("due"), static_cast<std::int64_t>(due_));
    w.write(n("times"), times_), w.write(n("G"), G_), w.write(n("G_defined"), G_defined_);
    const auto series = opt_.out / run_.series;
    w.write(n("series_bytes"), static_cast<std::uint64_t>(writer_ && std::filesystem::exists(series)
                                                              ? std::filesystem::file_size(series)
                                                              : 0));
    w.write(n("probes"), static_cast<std::int64_t>(probes_.size()));
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      const auto& p = probes_[k];
      const std::string q = n(message("probe", k));
      w.write(q + "/t", p.t), w.write(q + "/flags", p.flags), w.write(q + "/state", p.state);
      io::write_nested(w, q + "/values", p.values), io::write_nested(w, q + "/defined", p.defined);
    }
  }
  /// Continues a saved recorder with the same options in the same folder: the series file and the
  /// .pvd keep the saved frames (those a killed run wrote after its checkpoint are dropped) and
  /// finish() covers every frame.
  void load(const io::CheckpointReader& r, std::string_view prefix) {
    const auto n = [&](std::string_view x) { return io::record_name(prefix, x); };
    require(times_.empty() && !finished_, "solver::CgRecorder::load(): the recorder has recorded");
    io::expect_same(r, n("interval"), opt_.interval, "coarse-graining interval", "recorder");
    io::expect_same(r, n("t_start"), opt_.t_start, "coarse-graining start", "recorder");
    io::expect_same(r, n("rves"), static_cast<std::int64_t>(grid_.nodes.size()), "RVEs",
                    "recorder");
    io::expect_same(r, n("probes"), static_cast<std::int64_t>(probes_.size()), "probes",
                    "recorder");
    std::int64_t due = 0;
    r.read(n("due"), due);
    due_ = static_cast<index_t>(due);
    times_ = r.read_vector<double>(n("times"));
    G_ = r.read_vector<double>(n("G"));
    G_defined_ = r.read_vector<std::uint8_t>(n("G_defined"));
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      auto& p = probes_[k];
      const std::string q = n(message("probe", k));
      p.t = r.read_vector<double>(q + "/t");
      p.flags = r.read_vector<std::uint32_t>(q + "/flags");
      p.state = r.read_vector<int>(q + "/state");
      io::read_nested(r, q + "/values", p.values), io::read_nested(r, q + "/defined", p.defined);
    }
    std::uint64_t bytes = 0;
    r.read(n("series_bytes"), bytes);
    const auto series = opt_.out / run_.series;
    if (bytes > 0 && std::filesystem::exists(series) && std::filesystem::file_size(series) > bytes)
      std::filesystem::resize_file(series, bytes);  // frames written after the checkpoint
    resume_frames_ = frames() > 0 ? frames() : -1;
    if (opt_.vti)
      for (index_t f = 0; f < frames(); ++f)
        if (f % opt_.vti_every == 0) pvd_->add(times_[static_cast<std::size_t>(f)], vti_path(f));
  }

  [[nodiscard]] const cg::study::StudyGrid<D>& grid() const { return grid_; }
  [[nodiscard]] const cg::FieldTable& last() const { return table_; }
  [[nodiscard]] index_t frames() const { return static_cast<index_t>(times_.size()); }
  [[nodiscard]] const std::vector<cg::study::ProbeSeries>& probes() const { return probes_; }
  [[nodiscard]] const cg::study::StudyRun& run() const { return run_; }

 private:
  [[nodiscard]] std::filesystem::path vti_path(index_t frame) const {
    char name[64];
    std::snprintf(name, sizeof name, "fields_%05lld.vti", static_cast<long long>(frame));
    return opt_.out / name;
  }
  [[nodiscard]] double next_time() const {
    return opt_.t_start + static_cast<double>(due_) * opt_.interval;
  }

  template <class Sys>
  void sample(double t, const Sys& system) {
    views_.update(system);
    engine_.bin(views_.particles, views_.contacts);
    cg::study::block_to_nodes(engine_.raw(), grid_.block, nodes_);
    table_ = cg::RheologyFields::evaluate(nodes_, opt_.rheology);
    if (!writer_)
      writer_.emplace(opt_.out / run_.series, grid_.nodes, grid_.block, table_, resume_frames_);
    writer_->write(t, table_);
    const index_t frame = frames();
    if (opt_.vti && frame % opt_.vti_every == 0) {
      cg::write_vti(vti_path(frame), grid_.nodes, table_);
      pvd_->add(t, vti_path(frame));
    }
    for (auto& p : probes_) p.append(t, table_);
    const index_t cG = table_.column("G");
    for (index_t c = 0; c < table_.n; ++c) {
      G_.push_back(table_.at(cG, c));
      G_defined_.push_back(table_.defined(cG, c) ? 1 : 0);
    }
    times_.push_back(t);
  }

  CgRecorderOptions opt_;
  cg::study::StudyGrid<D> grid_;
  Engine engine_;
  CgViews<T, D> views_;
  cg::RawFields<D> nodes_;
  cg::FieldTable table_;
  cg::study::StudyRun run_;
  std::vector<cg::study::ProbeSeries> probes_;
  std::optional<cg::study::SeriesWriter> writer_;
  std::optional<io::PvdWriter> pvd_;
  std::vector<double> times_, G_;
  std::vector<std::uint8_t> G_defined_;
  index_t due_ = 0;
  index_t resume_frames_ = -1;  ///< frames of a loaded series on disk (-1: a new series)
  bool finished_ = false;
};

}  // namespace lbdem::solver
