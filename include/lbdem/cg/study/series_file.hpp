#pragma once
// A compact binary file of CG field tables over time: every field of every RVE of a grid, frame
// after frame, as float32 (plus the flags word per RVE), appended and flushed one frame at a
// time, so a run that stops early leaves every finished frame readable. Little- or big-endian as
// written (the byte-order mark tells); the reader refuses the other order.
//
// Layout (offsets in bytes; u32 = uint32, f64 = IEEE double, f32 = IEEE float):
//    0   8  magic "LBDEMCGS"
//    8   4  u32 version (1)
//   12   4  u32 byte-order mark 0x01020304
//   16   4  u32 D, the particle dimension (2 or 3)
//   20   4  u32 block: RVE = block cells per resolved axis around each node (1: the cells)
//   24   4  u32 resolved axes (bit a: axis a)
//   28   4  u32 periodic axes (bit a: axis a)
//   32  12  u32 n[3]: RVEs per axis (1 beyond D; an unresolved axis has 1)
//   44   4  (zero)
//   48  24  f64 lo[3]: RVE grid corner; RVE i's centre along axis a is lo[a] + (i + ½) h[a]
//   72  24  f64 h[3]: RVE spacing (the extent of an unresolved axis)
//   96   4  u32 ncol, the number of fields
//  100   4  u32 nbytes of the names block
//  104   .  names block: ncol field names, each followed by '\n'
//    .   .  u32 undefined_if[ncol]: the cg::Undefined flags that make each field undefined
// header end = 104 + nbytes + 4 ncol. Then frames, each 8 + 4 N (1 + ncol) bytes, N = n0 n1 n2:
//           f64 t; u32 flags[N]; f32 value[ncol][N] (field by field; RVE index x fastest)
// A value is undefined where flags & undefined_if[field] != 0 (and stored as 0).
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "lbdem/cg/grid.hpp"
#include "lbdem/cg/table.hpp"
#include "lbdem/core/error.hpp"

namespace lbdem::cg::study {

inline constexpr char series_magic[8] = {'L', 'B', 'D', 'E', 'M', 'C', 'G', 'S'};
inline constexpr std::uint32_t series_version = 1;
inline constexpr std::uint32_t series_byte_order = 0x01020304u;

/// What a series file's header holds.
struct SeriesHeader {
  int dim = 3;
  int block = 1;
  unsigned mask = 0, periodic = 0;
  std::array<index_t, 3> n{1, 1, 1};
  std::array<double, 3> lo{0, 0, 0}, h{1, 1, 1};
  std::vector<std::string> names;
  std::vector<std::uint32_t> undefined_if;

  [[nodiscard]] index_t rves() const { return n[0] * n[1] * n[2]; }
  [[nodiscard]] index_t frame_bytes() const {
    return 8 + 4 * rves() * (1 + static_cast<index_t>(names.size()));
  }
  /// The RVE grid (D must be the header's dimension).
  template <int D>
  [[nodiscard]] Grid<D> grid() const {
    require(D == dim, "cg::study: the series holds ", dim, "D data, read as ", D, "D");
    Grid<D> g;
    for (int a = 0; a < D; ++a) {
      g.n[a] = n[static_cast<std::size_t>(a)];
      g.lo[a] = lo[static_cast<std::size_t>(a)];
      g.h[a] = h[static_cast<std::size_t>(a)];
      g.hi[a] = g.lo[a] + static_cast<double>(g.n[a]) * g.h[a];
    }
    g.mask = mask;
    g.periodic = periodic;
    return g;
  }
};

namespace detail {
template <class T>
void put(std::string& out, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}
template <class T>
T get(const std::vector<char>& in, std::size_t at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof(T));
  return v;
}
}  // namespace detail

/// Appends field tables of one grid to a series file (created or truncated on construction; or,
/// with `frames_on_disk`, continued after that many frames: a restarted run's).
class SeriesWriter {
 public:
  template <int D>
  SeriesWriter(const std::filesystem::path& path, const Grid<D>& grid, int block,
               const FieldTable& layout, index_t frames_on_disk = -1)
      : path_(path) {
    h_.dim = D;
    h_.block = block;
    h_.mask = grid.mask;
    h_.periodic = grid.periodic;
    for (int a = 0; a < D; ++a) {
      h_.n[static_cast<std::size_t>(a)] = grid.n[a];
      h_.lo[static_cast<std::size_t>(a)] = grid.lo[a];
      h_.h[static_cast<std::size_t>(a)] = grid.h[a];
    }
    h_.names = layout.names;
    h_.undefined_if = layout.undefined_if;
    require(layout.n == h_.rves(), "cg::study::SeriesWriter: the table has ", layout.n,
            " RVEs, the grid ", h_.rves());
    std::string head(series_magic, 8);
    detail::put(head, series_version);
    detail::put(head, series_byte_order);
    for (const std::uint32_t v :
         {static_cast<std::uint32_t>(D), static_cast<std::uint32_t>(block), h_.mask, h_.periodic})
      detail::put(head, v);
    for (const index_t v : h_.n) detail::put(head, static_cast<std::uint32_t>(v));
    detail::put(head, std::uint32_t{0});
    for (const double v : h_.lo) detail::put(head, v);
    for (const double v : h_.h) detail::put(head, v);
    std::string names;
    for (const auto& s : h_.names) {
      require(s.find('\n') == std::string::npos, "cg::study::SeriesWriter: field name '", s,
              "' contains a line break");
      names += s + '\n';
    }
    detail::put(head, static_cast<std::uint32_t>(h_.names.size()));
    detail::put(head, static_cast<std::uint32_t>(names.size()));
    head += names;
    for (const std::uint32_t u : h_.undefined_if) detail::put(head, u);
    if (frames_on_disk >= 0) {  // the same header, then exactly that many whole frames
      std::error_code ec;
      const auto size = std::filesystem::file_size(path, ec);
      std::string old(head.size(), '\0');
      std::ifstream(path, std::ios::binary)
          .read(old.data(), static_cast<std::streamsize>(old.size()));
      require(!ec && old == head, "cg::study: '", path.string(),
              "' is not the series to continue (another grid or field set)");
      const auto want = static_cast<std::uintmax_t>(head.size()) +
                        static_cast<std::uintmax_t>(frames_on_disk * h_.frame_bytes());
      require(size >= want, "cg::study: '", path.string(), "' holds fewer than the ",
              frames_on_disk, " frames to continue after");
      std::filesystem::resize_file(path, want);
      out_.open(path, std::ios::binary | std::ios::app);
      require(out_.good(), "cg::study: cannot write '", path.string(), "'");
      frames_ = frames_on_disk;
      return;
    }
    out_.open(path, std::ios::binary | std::ios::trunc);
    require(out_.good(), "cg::study: cannot write '", path.string(), "'");
    out_.write(head.data(), static_cast<std::streamsize>(head.size()));
    out_.flush();
  }

  /// Appends one frame (the table must have the layout's fields, in order).
  void write(double t, const FieldTable& table) {
    require(table.n == h_.rves() && table.names == h_.names,
            "cg::study::SeriesWriter: ", path_.string(),
            ": the table's RVEs or fields differ from the file's");
    frame_.clear();
    detail::put(frame_, t);
    frame_.append(reinterpret_cast<const char*>(table.flags.data()),
                  table.flags.size() * sizeof(std::uint32_t));
    values_.resize(table.data.size());
    for (std::size_t q = 0; q < table.data.size(); ++q)
      values_[q] = static_cast<float>(table.data[q]);
    frame_.append(reinterpret_cast<const char*>(values_.data()), values_.size() * sizeof(float));
    out_.write(frame_.data(), static_cast<std::streamsize>(frame_.size()));
    out_.flush();
    require(out_.good(), "cg::study: writing '", path_.string(), "' failed");
    ++frames_;
  }
  [[nodiscard]] index_t frames() const { return frames_; }
  [[nodiscard]] const SeriesHeader& header() const { return h_; }
  void close() { out_.close(); }

 private:
  std::filesystem::path path_;
  SeriesHeader h_;
  std::ofstream out_;
  std::string frame_;
  std::vector<float> values_;
  index_t frames_ = 0;
};

/// Reads a series file: the header, and any frame as a FieldTable (values back to double). A last
/// frame cut short (a run stopped while writing) is not counted.
class SeriesReader {
 public:
  explicit SeriesReader(const std::filesystem::path& path) : path_(path) {
    in_.open(path, std::ios::binary);
    require(in_.good(), "cg::study: cannot open '", path.string(), "'");
    const auto size = static_cast<index_t>(std::filesystem::file_size(path));
    std::vector<char> b(104);
    require(size >= 104 && read_at(0, b.data(), 104), "cg::study: '", path.string(),
            "' is too short for a series header");
    require(std::memcmp(b.data(), series_magic, 8) == 0, "cg::study: '", path.string(),
            "' is not a cg series file (magic LBDEMCGS)");
    const auto order = detail::get<std::uint32_t>(b, 12);
    require(order == series_byte_order, "cg::study: '", path.string(),
            "' was written with the other byte order");
    const auto version = detail::get<std::uint32_t>(b, 8);
    require(version == series_version, "cg::study: '", path.string(), "' has format version ",
            version, ", this reader knows ", series_version);
    h_.dim = static_cast<int>(detail::get<std::uint32_t>(b, 16));
    h_.block = static_cast<int>(detail::get<std::uint32_t>(b, 20));
    h_.mask = detail::get<std::uint32_t>(b, 24);
    h_.periodic = detail::get<std::uint32_t>(b, 28);
    for (std::size_t a = 0; a < 3; ++a) {
      h_.n[a] = detail::get<std::uint32_t>(b, 32 + 4 * a);
      h_.lo[a] = detail::get<double>(b, 48 + 8 * a);
      h_.h[a] = detail::get<double>(b, 72 + 8 * a);
    }
    require(h_.dim == 2 || h_.dim == 3, "cg::study: '", path.string(), "': dimension ", h_.dim);
    const auto ncol = detail::get<std::uint32_t>(b, 96);
    const auto nbytes = detail::get<std::uint32_t>(b, 100);
    const double frame = 4.0 * double(h_.n[0]) * double(h_.n[1]) * double(h_.n[2]) * (1.0 + ncol);
    require(h_.n[0] >= 1 && h_.n[1] >= 1 && h_.n[2] >= 1 && frame < 0x1p62, "cg::study: '",
            path.string(), "': an RVE grid of ", h_.n[0], " x ", h_.n[1], " x ", h_.n[2],
            " is empty or too large");
    header_bytes_ = 104 + static_cast<index_t>(nbytes) + 4 * static_cast<index_t>(ncol);
    require(size >= header_bytes_, "cg::study: '", path.string(), "': header cut short");
    std::vector<char> rest(static_cast<std::size_t>(header_bytes_ - 104));
    require(read_at(104, rest.data(), static_cast<index_t>(rest.size())), "cg::study: '",
            path.string(), "': cannot read the header");
    std::string name;
    for (std::uint32_t k = 0; k < nbytes; ++k) {
      if (rest[k] == '\n') {
        h_.names.push_back(name);
        name.clear();
      } else {
        name += rest[k];
      }
    }
    require(h_.names.size() == ncol, "cg::study: '", path.string(), "': ", h_.names.size(),
            " field names for ", ncol, " fields");
    for (std::uint32_t k = 0; k < ncol; ++k)
      h_.undefined_if.push_back(detail::get<std::uint32_t>(rest, nbytes + 4 * k));
    frames_ = (size - header_bytes_) / h_.frame_bytes();
  }

  [[nodiscard]] const SeriesHeader& header() const { return h_; }
  [[nodiscard]] index_t frames() const { return frames_; }

  /// Frame k into `table` (resized to the file's layout on first use); returns its time.
  double read(index_t k, FieldTable& table) {
    require(k >= 0 && k < frames_, "cg::study: '", path_.string(), "': frame ", k, " of 0 .. ",
            frames_ - 1);
    const index_t n = h_.rves(), ncol = static_cast<index_t>(h_.names.size());
    if (table.n != n || table.names != h_.names) {
      table = FieldTable(n);
      for (index_t c = 0; c < ncol; ++c)
        table.add(h_.names[static_cast<std::size_t>(c)],
                  h_.undefined_if[static_cast<std::size_t>(c)]);
    }
    buf_.resize(static_cast<std::size_t>(h_.frame_bytes()));
    require(read_at(header_bytes_ + k * h_.frame_bytes(), buf_.data(), h_.frame_bytes()),
            "cg::study: '", path_.string(), "': cannot read frame ", k);
    const auto t = detail::get<double>(buf_, 0);
    std::memcpy(table.flags.data(), buf_.data() + 8, static_cast<std::size_t>(n) * 4);
    const char* v = buf_.data() + 8 + 4 * n;
    for (index_t q = 0; q < n * ncol; ++q) {
      float f;
      std::memcpy(&f, v + 4 * q, 4);
      table.data[static_cast<std::size_t>(q)] = f;
    }
    return t;
  }
  /// The time of frame k only.
  double time(index_t k) {
    require(k >= 0 && k < frames_, "cg::study: frame ", k, " of 0 .. ", frames_ - 1);
    char b[8];
    require(read_at(header_bytes_ + k * h_.frame_bytes(), b, 8), "cg::study: cannot read '",
            path_.string(), "'");
    double t;
    std::memcpy(&t, b, 8);
    return t;
  }

 private:
  bool read_at(index_t at, char* dst, index_t bytes) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(dst, static_cast<std::streamsize>(bytes));
    return static_cast<index_t>(in_.gcount()) == bytes;
  }

  std::filesystem::path path_;
  std::ifstream in_;
  SeriesHeader h_;
  index_t header_bytes_ = 0;
  index_t frames_ = 0;
  std::vector<char> buf_;
};

}  // namespace lbdem::cg::study
