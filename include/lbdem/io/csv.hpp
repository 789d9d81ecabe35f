#pragma once
// CSV time series with a header row.
//
//   io::CsvWriter w(dir / "probe.csv", {"step", "t", "phase", "mu"});
//   w.row({step, t, "fluid", mu});   // numbers and text mixed
//   w.row({1.0, 2.0, 3.0, 4.0});     // or all numbers
//
// Numbers are written as the shortest text that reads back to the same value (std::to_chars),
// so a double survives the round trip bit for bit — the precision max_digits10 guarantees, without
// trailing noise digits. Integers are written exactly; non-finite values as nan / inf / -inf
// (what numpy and pandas read). Text cells are quoted per RFC 4180 when they contain a comma,
// quote or line break. A row whose width differs from the header is an InputError. The file is
// flushed by flush() and when the writer is destroyed.
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem::io {

/// One CSV cell: a number (floating or integer) or a piece of text. Implicit so that a braced row
/// {step, t, "name"} reads like the line it writes; it views text, so use it within the call.
class CsvCell {
 public:
  template <class T>
  requires(std::is_arithmetic_v<T> && !std::is_same_v<T, bool> && !std::is_same_v<T, char>)
      CsvCell(T v) {  // NOLINT(google-explicit-constructor)
    if constexpr (std::is_floating_point_v<T>) {
      kind_ = Kind::real;
      real_ = static_cast<double>(v);
    } else if constexpr (std::is_signed_v<T>) {
      kind_ = Kind::integer;
      int_ = static_cast<std::int64_t>(v);
    } else {
      kind_ = Kind::unsigned_integer;
      uint_ = static_cast<std::uint64_t>(v);
    }
  }
  CsvCell(bool b) : kind_(Kind::integer), int_(b ? 1 : 0) {}  // NOLINT
  CsvCell(char) = delete;  // ambiguous: a character or its code? pass a string or an int
  CsvCell(const char* s) : kind_(Kind::text), text_(s) {}         // NOLINT
  CsvCell(std::string_view s) : kind_(Kind::text), text_(s) {}    // NOLINT
  CsvCell(const std::string& s) : kind_(Kind::text), text_(s) {}  // NOLINT

  void append_to(std::string& out) const {
    char buf[64];
    std::to_chars_result res{};
    switch (kind_) {
      case Kind::real:
        res = std::to_chars(buf, buf + sizeof buf, real_);
        break;
      case Kind::integer:
        res = std::to_chars(buf, buf + sizeof buf, int_);
        break;
      case Kind::unsigned_integer:
        res = std::to_chars(buf, buf + sizeof buf, uint_);
        break;
      case Kind::text:
        append_text(out, text_);
        return;
    }
    out.append(buf, res.ptr);
  }

  static void append_text(std::string& out, std::string_view s) {
    if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
      out += s;
      return;
    }
    out += '"';
    for (const char c : s) {
      if (c == '"') out += '"';  // quotes are doubled inside a quoted field
      out += c;
    }
    out += '"';
  }

 private:
  enum class Kind { real, integer, unsigned_integer, text };
  Kind kind_;
  double real_ = 0;
  std::int64_t int_ = 0;
  std::uint64_t uint_ = 0;
  std::string_view text_;
};

class CsvWriter {
 public:
  /// Creates (truncates) `path`, creating missing parent directories, and writes the header.
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> header)
      : path_(path), width_(header.size()) {
    require(!header.empty(), "CSV '", path.string(), "' needs at least one column");
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    os_.open(path, std::ios::binary | std::ios::trunc);
    require(static_cast<bool>(os_), "cannot open '", path.string(), "' for writing");
    std::string line;
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (k) line += ',';
      CsvCell::append_text(line, header[k]);
    }
    write_line(line);
    rows_ = 0;  // count data rows only
  }
  /// Continues `path` as an earlier run with the same header wrote it: keeps the header and the
  /// first `keep_rows` data rows, drops the rest (rows a killed run wrote after its checkpoint)
  /// and appends from there. A restarted run's file then reads as one uninterrupted run's.
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> header,
            std::size_t keep_rows)
      : path_(path), width_(header.size()) {
    std::vector<std::string> lines;
    {
      std::ifstream is(path, std::ios::binary);
      require(static_cast<bool>(is), "cannot open '", path.string(), "' to continue it");
      for (std::string l; lines.size() < keep_rows + 1 && std::getline(is, l);)
        lines.push_back(std::move(l));
    }
    std::string head;
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (k) head += ',';
      CsvCell::append_text(head, header[k]);
    }
    require(!lines.empty() && lines[0] == head, "CSV '", path.string(), "' does not start with '",
            head, "'");
    require(lines.size() == keep_rows + 1, "CSV '", path.string(), "' has ", lines.size() - 1,
            " data rows, fewer than the ", keep_rows, " to keep");
    os_.open(path, std::ios::binary | std::ios::trunc);
    require(static_cast<bool>(os_), "cannot open '", path.string(), "' for writing");
    for (std::string& l : lines) write_line(l);
    rows_ = keep_rows;
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&&) = default;
  CsvWriter& operator=(CsvWriter&&) = default;
  ~CsvWriter() = default;  // the ofstream flushes and closes

  /// A row of numbers and/or text; must have as many cells as the header has columns.
  void row(std::initializer_list<CsvCell> cells) {
    check_width(cells.size());
    std::string line;
    bool first = true;
    for (const CsvCell& c : cells) {
      if (!first) line += ',';
      first = false;
      c.append_to(line);
    }
    write_line(line);
  }
  /// A row of numbers whose width is known only at run time.
  void row(std::span<const double> values) {
    check_width(values.size());
    std::string line;
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (k) line += ',';
      CsvCell(values[k]).append_to(line);
    }
    write_line(line);
  }

  void flush() {
    os_.flush();
    require(static_cast<bool>(os_), "failed writing '", path_.string(), "'");
  }
  [[nodiscard]] std::size_t columns() const noexcept { return width_; }
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  void check_width(std::size_t n) const {
    require(n == width_, "CSV '", path_.string(), "': row ", rows_ + 1, " has ", n,
            " values but the header has ", width_, " columns");
  }
  void write_line(std::string& line) {
    line += '\n';
    os_.write(line.data(), static_cast<std::streamsize>(line.size()));
    require(static_cast<bool>(os_), "failed writing '", path_.string(), "'");
    ++rows_;
  }

  std::filesystem::path path_;
  std::size_t width_;
  std::size_t rows_ = 0;  // data rows written
  std::ofstream os_;
};

}  // namespace lbdem::io
