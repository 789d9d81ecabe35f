#pragma once
// The pieces every save(CheckpointWriter&, prefix) / load(const CheckpointReader&, prefix) of a
// simulation object shares (lbm::Fluid, dem::System, solver::Solver, their couplings):
//  - record names under a prefix ("solver/fluid/f");
//  - arrays of plain structs (Eigen vectors, contact histories, packed links) as their raw bytes,
//    so that a restart reproduces every bit; nested arrays as offsets + concatenated bytes;
//  - configuration checks that refuse a mismatch with a message naming both values
//    ("checkpoint 'x.ckp' has 672 particles, this object 671").
// Raw records hold the element size too (<name>.size): a struct that changed size is refused.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/io/checkpoint.hpp"

namespace lbdem::io {

/// `prefix/name` (just `name` for an empty prefix).
inline std::string record_name(std::string_view prefix, std::string_view name) {
  std::string s(prefix);
  if (!s.empty()) s += '/';
  s += name;
  return s;
}

/// Name of a floating-point type as checkpoints record it.
template <class T>
constexpr const char* real_type_name() {
  if constexpr (std::is_same_v<T, float>)
    return "float32";
  else if constexpr (std::is_same_v<T, double>)
    return "float64";
  else
    return "long double";
}

/// Objects a raw record may hold: no pointers inside, copyable as bytes. Eigen's fixed-size
/// vectors qualify in practice but declare their own copy constructor, hence the weaker test.
template <class X>
concept RawRecord =
    std::is_standard_layout_v<X> && std::is_copy_constructible_v<X> && !std::is_pointer_v<X>;

/// The bytes of `data` as record `name` (and its element size as `name.size`).
template <RawRecord X>
void write_raw(CheckpointWriter& w, std::string_view name, std::span<const X> data) {
  w.write(std::string(name) + ".size", static_cast<std::uint64_t>(sizeof(X)));
  w.write(name, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(data.data()),
                                              data.size_bytes()));
}
template <RawRecord X, class A>
void write_raw(CheckpointWriter& w, std::string_view name, const std::vector<X, A>& v) {
  write_raw(w, name, std::span<const X>(v.data(), v.size()));
}

/// Number of elements of raw record `name` (checks the element size).
template <RawRecord X>
[[nodiscard]] std::size_t raw_count(const CheckpointReader& r, std::string_view name) {
  std::uint64_t size = 0;
  r.read(std::string(name) + ".size", size);
  require(size == sizeof(X), "checkpoint record '", name, "' holds elements of ", size,
          " bytes, this build's are ", sizeof(X));
  const std::size_t bytes = r.count(name);
  require(bytes % sizeof(X) == 0, "checkpoint record '", name, "' holds ", bytes,
          " bytes, not a whole number of ", sizeof(X), "-byte elements");
  return bytes / sizeof(X);
}

/// Reads raw record `name` into `out`, whose size must equal the record's.
template <RawRecord X>
void read_raw(const CheckpointReader& r, std::string_view name, std::span<X> out) {
  const std::size_t n = raw_count<X>(r, name);
  require(n == out.size(), "checkpoint record '", name, "' has ", n, " elements, the destination ",
          out.size());
  std::vector<std::uint8_t> bytes(out.size_bytes());
  r.read(name, std::span<std::uint8_t>(bytes));
  if (!bytes.empty()) std::memcpy(static_cast<void*>(out.data()), bytes.data(), bytes.size());
}
/// Reads raw record `name` into `v`, resized to the record's length.
template <RawRecord X, class A>
void read_raw(const CheckpointReader& r, std::string_view name, std::vector<X, A>& v) {
  v.resize(raw_count<X>(r, name));
  read_raw(r, name, std::span<X>(v.data(), v.size()));
}

/// A vector of vectors as `name.offsets` (n + 1 element offsets) and the raw `name`.
template <RawRecord X, class A, class B>
void write_nested(CheckpointWriter& w, std::string_view name,
                  const std::vector<std::vector<X, A>, B>& v) {
  std::vector<std::uint64_t> offsets(v.size() + 1, 0);
  std::vector<X> flat;
  for (std::size_t k = 0; k < v.size(); ++k) offsets[k + 1] = offsets[k] + v[k].size();
  flat.reserve(static_cast<std::size_t>(offsets.back()));
  for (const auto& row : v) flat.insert(flat.end(), row.begin(), row.end());
  w.write(std::string(name) + ".offsets", offsets);
  write_raw(w, name, flat);
}
template <RawRecord X, class A, class B>
void read_nested(const CheckpointReader& r, std::string_view name,
                 std::vector<std::vector<X, A>, B>& v) {
  const auto offsets = r.read_vector<std::uint64_t>(std::string(name) + ".offsets");
  std::vector<X> flat;
  read_raw(r, name, flat);
  require(!offsets.empty() && offsets.back() == flat.size(), "checkpoint record '", name,
          "' does not match its offsets");
  v.resize(offsets.size() - 1);
  for (std::size_t k = 0; k + 1 < offsets.size(); ++k) {
    require(offsets[k] <= offsets[k + 1], "checkpoint record '", name, "' has decreasing offsets");
    v[k].assign(flat.begin() + static_cast<std::ptrdiff_t>(offsets[k]),
                flat.begin() + static_cast<std::ptrdiff_t>(offsets[k + 1]));
  }
}

/// Refuses a checkpoint whose record `name` differs from this object's `mine`: "<what>: the
/// checkpoint has <theirs>, this <who> <mine>" (e.g. "particles: the checkpoint has 672, this
/// solver 671").
template <CheckpointScalar V>
void expect_same(const CheckpointReader& r, std::string_view name, V mine, std::string_view what,
                 std::string_view who = "object") {
  V theirs{};
  r.read(name, theirs);
  require(theirs == mine, what, ": the checkpoint has ", +theirs, ", this ", who, " ", +mine);
}
inline void expect_same(const CheckpointReader& r, std::string_view name, std::string_view mine,
                        std::string_view what, std::string_view who = "object") {
  const std::string theirs = r.read_string(name);
  require(theirs == mine, what, ": the checkpoint has ", theirs, ", this ", who, " ", mine);
}

/// A bool as one byte.
inline void write_flag(CheckpointWriter& w, std::string_view name, bool b) {
  w.write(name, static_cast<std::uint8_t>(b ? 1 : 0));
}
[[nodiscard]] inline bool read_flag(const CheckpointReader& r, std::string_view name) {
  std::uint8_t b = 0;
  r.read(name, b);
  return b != 0;
}

}  // namespace lbdem::io
