#pragma once
// The collapse driver's checkpoints (--checkpoint-every, --restart; run.hpp writes and reads
// them): the solver's whole state, the driver's own (the last recorded front, the limiter's
// sums, how far the output files got) and the physics flags, which a restart must repeat.
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/io/checkpoint.hpp"
#include "lbdem/io/json.hpp"

namespace lbdem::examples::collapse {

inline constexpr const char* checkpoint_kind = "lbdem-collapse";
inline constexpr std::uint64_t checkpoint_version = 1;

/// Flag name (without dashes) and value of every flag that changes the physics: all but the
/// outputs, their cadences, the end time and the checkpointing itself.
inline std::vector<std::pair<std::string, std::string>> physics_flags(const io::Json& inputs) {
  static const std::set<std::string> not_physics = {
      "out",      "t-end",  "csv-every",        "vtk-every",       "snapshot-every",
      "cg-every", "probes", "checkpoint-every", "checkpoint-wall", "restart"};
  std::vector<std::pair<std::string, std::string>> flags;
  for (const std::string& k : inputs.keys())
    if (!not_physics.count(k)) flags.emplace_back(k, inputs[k].dump(0));
  return flags;
}

inline void write_physics_flags(io::CheckpointWriter& w,
                                const std::vector<std::pair<std::string, std::string>>& flags) {
  std::string names;
  for (const auto& [k, v] : flags) {
    names += k + '\n';
    w.write("flags/" + k, std::string_view(v));
  }
  w.write("flags", std::string_view(names));
}

/// Refuses a checkpoint written with other physics flags, naming the flag and both values.
inline void check_physics_flags(const io::CheckpointReader& r,
                                const std::vector<std::pair<std::string, std::string>>& flags) {
  const std::string names = r.read_string("flags");
  for (const auto& [k, v] : flags) {
    require(r.has("flags/" + k), "--restart: the checkpoint does not record --", k,
            " (written by another version of the driver)");
    const std::string theirs = r.read_string("flags/" + k);
    require(theirs == v, "--restart: --", k, " differs: the checkpoint has ", theirs, ", this run ",
            v, "; a restart must repeat every physics flag");
  }
  for (std::size_t b = 0; b < names.size();) {
    const std::size_t e = names.find('\n', b);
    const std::string k = names.substr(b, e - b);
    bool known = false;
    for (const auto& f : flags) known = known || f.first == k;
    require(known, "--restart: the checkpoint has a flag --", k, " this driver does not know");
    b = e + 1;
  }
}

/// The loop's records a restarted run continues from, so that its outputs and summary are an
/// uninterrupted run's.
struct DriverState {
  double front = 0, height = 0, t_front = 0;  ///< the last recorded front and when
  double lim_window = 0, lim_cells = 0, lim_max = 0;
  std::uint64_t front_rows = 0, limiter_rows = 0;     ///< rows of front.csv and limiter.csv
  std::vector<double> particle_frames, fluid_frames;  ///< times of the VTK series' frames
  std::vector<double> snapshots;                      ///< times of the --snapshot-every series

  void save(io::CheckpointWriter& w) const {
    w.write("driver/records",
            std::vector<double>{front, height, t_front, lim_window, lim_cells, lim_max});
    w.write("driver/rows", std::vector<std::uint64_t>{front_rows, limiter_rows});
    w.write("driver/particle_frames", particle_frames);
    w.write("driver/fluid_frames", fluid_frames);
    w.write("driver/snapshots", snapshots);
  }
  void load(const io::CheckpointReader& r) {
    const auto rec = r.read_vector<double>("driver/records");
    const auto rows = r.read_vector<std::uint64_t>("driver/rows");
    require(rec.size() == 6 && rows.size() == 2,
            "--restart: the checkpoint's driver records "
            "have the wrong length");
    front = rec[0], height = rec[1], t_front = rec[2];
    lim_window = rec[3], lim_cells = rec[4], lim_max = rec[5];
    front_rows = rows[0], limiter_rows = rows[1];
    particle_frames = r.read_vector<double>("driver/particle_frames");
    fluid_frames = r.read_vector<double>("driver/fluid_frames");
    snapshots = r.read_vector<double>("driver/snapshots");
  }
};

}  // namespace lbdem::examples::collapse
