#pragma once
// A time series of numbered dataset files and the `.pvd` collection that lists them, for
// ParaView:
//
//   io::Series fluid(out, "fluid", ".vti");   // out/fluid.pvd now (empty), files fluid_0000.vti, …
//   fluid.write(s.time(), [&](const std::filesystem::path& p) { solver::write_fluid(s, p); });
//
// write(t, f) calls f with the next file's path, then adds that file at time t to the .pvd
// (rewritten, so it is valid after every frame). If f throws, neither the counter nor the .pvd
// moves. Numbers have at least `digits` digits (zero-padded) and grow past them.
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <utility>

#include "lbdem/core/error.hpp"
#include "lbdem/io/vtk.hpp"

namespace lbdem::io {

class Series {
 public:
  /// Files `dir/name_NNNN<extension>` and the collection `dir/name.pvd` (`dir` is created).
  Series(std::filesystem::path dir, std::string name, std::string extension, int digits = 4)
      : dir_(std::move(dir)),
        name_(std::move(name)),
        extension_(std::move(extension)),
        digits_(digits),
        pvd_(checked(dir_, name_, extension_, digits_) / (name_ + ".pvd")) {}

  /// The path the next write() passes to its callback.
  [[nodiscard]] std::filesystem::path next_path() const {
    std::string n = std::to_string(count_);
    if (n.size() < static_cast<std::size_t>(digits_))
      n.insert(0, static_cast<std::size_t>(digits_) - n.size(), '0');
    return dir_ / (name_ + "_" + n + extension_);
  }

  /// Writes frame number size() at time `t`: write_file(path), then the .pvd. Returns the path.
  template <class F>
  std::filesystem::path write(double t, F&& write_file) {
    require(std::isfinite(t), "series '", name_, "': time must be finite, got ", t);
    auto path = next_path();
    std::forward<F>(write_file)(static_cast<const std::filesystem::path&>(path));
    pvd_.add(t, path);
    ++count_;
    return path;
  }

  /// Continues a series an earlier run wrote (a restart): frames 0 .. times.size() − 1 are on
  /// disk at those times; they are listed in the .pvd and the next write() numbers on.
  void resume(std::span<const double> times) {
    require(count_ == 0, "series '", name_, "': resume() after write()");
    for (const double t : times) {
      pvd_.add(t, next_path());
      ++count_;
    }
  }

  /// Frames written so far.
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] const std::filesystem::path& pvd_path() const noexcept { return pvd_.path(); }
  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return dir_; }

 private:
  static const std::filesystem::path& checked(const std::filesystem::path& dir,
                                              const std::string& name, const std::string& ext,
                                              int digits) {
    require(!name.empty() && name.find_first_of("/\\") == std::string::npos, "series name '", name,
            "' must be non-empty and hold no path separator");
    require(ext.size() >= 2 && ext[0] == '.' && ext.find_first_of("/\\") == std::string::npos,
            "series '", name, "': extension '", ext, "' must start with '.', e.g. \".vti\"");
    require(digits >= 1 && digits <= 18, "series '", name, "': ", digits,
            " digits, allowed range [1, 18]");
    std::filesystem::create_directories(dir.empty() ? std::filesystem::path(".") : dir);
    return dir;
  }

  std::filesystem::path dir_;
  std::string name_;
  std::string extension_;
  int digits_;
  PvdWriter pvd_;
  std::size_t count_ = 0;
};

}  // namespace lbdem::io
