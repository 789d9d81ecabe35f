#pragma once
// Binary checkpoints: named, typed, checksummed records behind a versioned header, so that a
// solver can save its complete state (populations, particles, contact history, step counter)
// and restart bitwise identically (docs/design.md §10).
//
//   {
//     io::CheckpointWriter w(dir / "state.ckp", "lbdem-fluid", 1);   // kind + schema version
//     w.write("step", step);
//     w.write("f", std::span<const double>(f));
//     w.commit();                                                     // atomic: see below
//   }
//   io::CheckpointReader r(dir / "state.ckp", "lbdem-fluid");
//   if (r.version() != 1) ...;                // the writer's schema version, for migrations
//   r.read("step", step);
//   r.read("f", std::span<double>(f));        // the size must match exactly
//
// Layout (all integers little-endian on the machines we run on; the header records the byte
// order and a reader on the other order refuses the file):
//   "LBDEMCKP" | u32 format (1) | u8 little-endian? | u32 len + kind | u64 schema version
//   records:  u32 len + name | u8 type | u64 count | count * size bytes | u64 hash of the bytes
//   end:      u32 0 | u64 hash of the header (everything before the first record)
// The writer writes to `<path>.tmp` and renames it over `path` on commit(), so a run killed while
// writing keeps its previous checkpoint; a writer destroyed without commit() removes the
// temporary file. Opening checks the structure and the header's hash, every read the record's
// hash (checkpoint_hash: FNV-1a over 8-byte words).
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem::io {

/// Element types a checkpoint record can hold.
template <class T>
concept CheckpointScalar = std::is_arithmetic_v<T> && !std::is_same_v<T, bool> &&
                           (sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);

namespace detail {

inline constexpr std::array<char, 8> checkpoint_magic = {'L', 'B', 'D', 'E', 'M', 'C', 'K', 'P'};
inline constexpr std::uint32_t checkpoint_format = 1;

/// Type tags: kind (float/signed/unsigned/char) * 16 + size in bytes.
template <CheckpointScalar T>
constexpr std::uint8_t checkpoint_type() {
  const unsigned kind = std::is_same_v<T, char>       ? 3u
                        : std::is_floating_point_v<T> ? 0u
                        : std::is_signed_v<T>         ? 1u
                                                      : 2u;
  return static_cast<std::uint8_t>(std::size_t{kind} * 16u + sizeof(T));
}

inline std::string checkpoint_type_name(std::uint8_t t) {
  const char* kinds[] = {"float", "int", "uint", "char"};
  const unsigned kind = t / 16u;
  if (kind > 3) return "unknown";
  return std::string(kinds[kind]) + std::to_string(8 * (t % 16u));
}

/// A 64-bit FNV-1a-style hash taken over 8-byte words (bytewise for the tail): one multiply per
/// word keeps checksumming a 300 MB population array well under a second.
inline std::uint64_t checkpoint_hash(const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  std::uint64_t h = 1469598103934665603ull;
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    std::uint64_t w;
    std::memcpy(&w, b + k, 8);
    h = (h ^ w) * 1099511628211ull;
  }
  for (; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  return h;
}

}  // namespace detail

class CheckpointWriter {
 public:
  /// Starts `<path>.tmp`; `kind` names what is stored (the reader must ask for the same), and
  /// `version` is the writer's schema version.
  CheckpointWriter(std::filesystem::path path, std::string_view kind, std::uint64_t version)
      : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
    require(!kind.empty(), "checkpoint kind is empty");
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
    os_.open(tmp_, std::ios::binary | std::ios::trunc);
    require(static_cast<bool>(os_), "cannot open '", tmp_.string(), "' for writing");
    put(detail::checkpoint_magic.data(), detail::checkpoint_magic.size());
    put_value(detail::checkpoint_format);
    put_value(static_cast<std::uint8_t>(std::endian::native == std::endian::little ? 1 : 0));
    put_string(kind);
    put_value(version);
    header_.assign(buffer_.begin(), buffer_.end());
    buffer_.clear();
  }
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  ~CheckpointWriter() {
    if (!committed_) {
      os_.close();
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);  // never leave a half-written file behind
    }
  }

  /// An array record.
  template <CheckpointScalar T>
  void write(std::string_view name, std::span<const T> data) {
    require(!committed_, "checkpoint '", path_.string(), "' already committed");
    require(!name.empty(), "checkpoint record name is empty");
    require(names_.insert(std::string(name)).second, "checkpoint record '", name,
            "' written twice");
    put_string(name);
    put_value(detail::checkpoint_type<T>());
    put_value(static_cast<std::uint64_t>(data.size()));
    put(data.data(), data.size_bytes());
    put_value(detail::checkpoint_hash(data.data(), data.size_bytes()));
  }
  template <CheckpointScalar T>
  void write(std::string_view name, const std::vector<T>& data) {
    write(name, std::span<const T>(data));
  }
  /// A single value.
  template <CheckpointScalar T>
  void write(std::string_view name, const T& value) {
    write(name, std::span<const T>(&value, 1));
  }
  void write(std::string_view name, std::string_view text) {
    write(name, std::span<const char>(text.data(), text.size()));
  }
  void write(std::string_view name, const char* text) { write(name, std::string_view(text)); }

  /// Writes the end marker and the file checksum, then atomically replaces `path`.
  void commit() {
    require(!committed_, "checkpoint '", path_.string(), "' already committed");
    put_value(std::uint32_t{0});
    put_value(detail::checkpoint_hash(header_.data(), header_.size()));
    os_.close();
    require(static_cast<bool>(os_), "failed writing '", tmp_.string(), "'");
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    require(!ec, "cannot rename '", tmp_.string(), "' to '", path_.string(), "': ", ec.message());
    committed_ = true;
  }

 private:
  void put(const void* p, std::size_t n) {
    if (header_.empty()) {  // still writing the header: keep a copy for its hash
      const auto* c = static_cast<const char*>(p);
      buffer_.insert(buffer_.end(), c, c + n);
    }
    os_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    require(static_cast<bool>(os_), "failed writing '", tmp_.string(), "'");
  }
  template <class V>
  void put_value(V v) {
    put(&v, sizeof v);
  }
  void put_string(std::string_view s) {
    put_value(static_cast<std::uint32_t>(s.size()));
    put(s.data(), s.size());
  }

  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream os_;
  std::vector<char> buffer_;  // header bytes while they are written
  std::vector<char> header_;
  std::set<std::string, std::less<>> names_;
  bool committed_ = false;
};

class CheckpointReader {
 public:
  /// Opens and validates the whole file (magic, format, byte order, kind, structure, checksum).
  CheckpointReader(const std::filesystem::path& path, std::string_view expected_kind)
      : path_(path) {
    std::ifstream is(path, std::ios::binary);
    require(static_cast<bool>(is), "cannot open checkpoint '", path.string(), "'");
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    require(!ec, "cannot read the size of checkpoint '", path.string(), "'");
    data_.resize(static_cast<std::size_t>(size));
    is.read(data_.data(), static_cast<std::streamsize>(data_.size()));
    require(static_cast<std::size_t>(is.gcount()) == data_.size(), "cannot read checkpoint '",
            path.string(), "'");
    std::array<char, 8> magic{};
    take(magic.data(), magic.size());
    require(magic == detail::checkpoint_magic, "'", path.string(), "' is not an lbdem checkpoint");
    const auto format = take_value<std::uint32_t>();
    require(format == detail::checkpoint_format, "checkpoint '", path.string(), "' has format ",
            format, ", this build reads format ", detail::checkpoint_format);
    const auto little = take_value<std::uint8_t>();
    require((little == 1) == (std::endian::native == std::endian::little), "checkpoint '",
            path.string(), "' was written on a machine of the other byte order");
    kind_ = take_string();
    require(kind_ == expected_kind, "checkpoint '", path.string(), "' holds '", kind_,
            "', expected '", expected_kind, "'");
    version_ = take_value<std::uint64_t>();
    const std::size_t header_end = pos_;
    for (;;) {
      const auto len = take_value<std::uint32_t>();
      if (len == 0) break;
      pos_ -= sizeof(std::uint32_t);
      Record r;
      const std::string name = take_string();
      r.type = take_value<std::uint8_t>();
      r.count = take_value<std::uint64_t>();
      const std::uint64_t size = r.type % 16u;
      require(size == 1 || size == 2 || size == 4 || size == 8, "checkpoint '", path.string(),
              "' record '", name, "' has an invalid type tag");
      require(r.count <= (data_.size() - pos_) / size, "checkpoint '", path.string(),
              "' is truncated in record '", name, "'");
      r.offset = pos_;
      pos_ += static_cast<std::size_t>(r.count * size);
      r.checksum = take_value<std::uint64_t>();
      records_[name] = r;
    }
    const auto stored = take_value<std::uint64_t>();
    require(stored == detail::checkpoint_hash(data_.data(), header_end), "checkpoint '",
            path.string(), "' is corrupt: its header checksum does not match");
    require(pos_ == data_.size(), "checkpoint '", path.string(), "' has trailing bytes");
  }

  [[nodiscard]] const std::string& kind() const noexcept { return kind_; }
  [[nodiscard]] std::uint64_t version() const noexcept { return version_; }
  [[nodiscard]] bool has(std::string_view name) const {
    return records_.count(std::string(name)) > 0;
  }
  /// Number of elements of a record.
  [[nodiscard]] std::size_t count(std::string_view name) const {
    return static_cast<std::size_t>(find(name).count);
  }

  /// Reads an array record into `out`, whose size must equal the record's.
  template <CheckpointScalar T>
  void read(std::string_view name, std::span<T> out) const {
    const Record& r = checked<T>(name);
    require(r.count == out.size(), "checkpoint '", path_.string(), "' record '", name, "' has ",
            r.count, " elements, the destination ", out.size());
    if (!out.empty()) std::memcpy(out.data(), data_.data() + r.offset, out.size_bytes());
  }
  template <CheckpointScalar T>
  void read(std::string_view name, T& value) const {
    read(name, std::span<T>(&value, 1));
  }
  template <CheckpointScalar T>
  [[nodiscard]] std::vector<T> read_vector(std::string_view name) const {
    std::vector<T> v(count(name));
    read(name, std::span<T>(v));
    return v;
  }
  [[nodiscard]] std::string read_string(std::string_view name) const {
    std::string s(count(name), '\0');
    read(name, std::span<char>(s.data(), s.size()));
    return s;
  }

 private:
  struct Record {
    std::uint8_t type = 0;
    std::uint64_t count = 0;
    std::size_t offset = 0;
    std::uint64_t checksum = 0;
  };

  const Record& find(std::string_view name) const {
    const auto it = records_.find(std::string(name));
    require(it != records_.end(), "checkpoint '", path_.string(), "' has no record '", name, "'");
    return it->second;
  }
  template <CheckpointScalar T>
  const Record& checked(std::string_view name) const {
    const Record& r = find(name);
    require(r.type == detail::checkpoint_type<T>(), "checkpoint '", path_.string(), "' record '",
            name, "' holds ", detail::checkpoint_type_name(r.type), ", read as ",
            detail::checkpoint_type_name(detail::checkpoint_type<T>()));
    const std::uint64_t h = detail::checkpoint_hash(data_.data() + r.offset,
                                                    static_cast<std::size_t>(r.count) * sizeof(T));
    require(h == r.checksum, "checkpoint '", path_.string(), "' record '", name,
            "' is corrupt (checksum mismatch)");
    return r;
  }
  void take(void* dst, std::size_t n) {
    require(n <= data_.size() - pos_, "checkpoint '", path_.string(), "' is truncated");
    std::memcpy(dst, data_.data() + pos_, n);
    pos_ += n;
  }
  template <class V>
  V take_value() {
    V v;
    take(&v, sizeof v);
    return v;
  }
  std::string take_string() {
    const auto n = take_value<std::uint32_t>();
    require(n <= data_.size() - pos_, "checkpoint '", path_.string(), "' is truncated");
    std::string s(data_.data() + pos_, n);
    pos_ += n;
    return s;
  }

  std::filesystem::path path_;
  std::vector<char> data_;
  std::size_t pos_ = 0;
  std::string kind_;
  std::uint64_t version_ = 0;
  std::map<std::string, Record, std::less<>> records_;
};

}  // namespace lbdem::io
