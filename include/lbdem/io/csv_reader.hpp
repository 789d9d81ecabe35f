#pragma once
// Numeric CSV tables as the reference data ships them: '#' lines (the citation) anywhere, one
// header row of column names, then rows of numbers.
//
//   const io::CsvTable t = io::read_csv_table(dir / "zick_homsy_drag_dilute.csv");
//   for (std::size_t r = 0; r < t.rows(); ++r) use(t.at(r, "phi"), t.at(r, "K"));
//   const std::vector<double>& K = t.column("K");
//
// A missing file, a short or non-numeric row (nan and inf included), or an unknown column is an
// InputError naming the file, the line and the value.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem::io {

class CsvTable {
 public:
  CsvTable(std::filesystem::path path, std::vector<std::string> names)
      : path_(std::move(path)), names_(std::move(names)), columns_(names_.size()) {}

  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }
  [[nodiscard]] std::size_t rows() const { return columns_.empty() ? 0 : columns_[0].size(); }
  [[nodiscard]] const std::vector<double>& column(std::string_view name) const {
    for (std::size_t k = 0; k < names_.size(); ++k)
      if (names_[k] == name) return columns_[k];
    std::string known;
    for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
    throw InputError(message("lbdem: CSV '", path_.string(), "' has no column '", name,
                             "' (columns: ", known, ")"));
  }
  [[nodiscard]] const std::vector<double>& column(std::size_t k) const {
    require(k < columns_.size(), "CSV '", path_.string(), "' has ", columns_.size(),
            " columns, asked for column ", k);
    return columns_[k];
  }
  [[nodiscard]] double at(std::size_t row, std::string_view name) const {
    const auto& c = column(name);
    require(row < c.size(), "CSV '", path_.string(), "' has ", c.size(), " rows, asked for row ",
            row);
    return c[row];
  }
  void append(std::vector<double> values) {
    for (std::size_t k = 0; k < values.size(); ++k) columns_[k].push_back(values[k]);
  }

 private:
  std::filesystem::path path_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

namespace detail {
inline std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t b = 0;
  while (true) {
    const std::size_t e = line.find(',', b);
    std::string_view cell = line.substr(b, e == std::string_view::npos ? e : e - b);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t' || cell.back() == '\r'))
      cell.remove_suffix(1);
    out.push_back(cell);
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  return out;
}
}  // namespace detail

/// Reads a numeric table (see the header comment).
inline CsvTable read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  require(static_cast<bool>(in), "cannot open CSV table '", path.string(), "'");
  std::string line;
  std::size_t number = 0;
  std::vector<std::string> names;
  while (names.empty() && std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    for (auto n : detail::split_commas(line)) names.emplace_back(n);
  }
  require(!names.empty(), "CSV table '", path.string(), "' has no header row");
  CsvTable t(path, names);
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    const auto cells = detail::split_commas(line);
    require(cells.size() == names.size(), "CSV table '", path.string(), "' line ", number, " has ",
            cells.size(), " values but the header has ", names.size(), " columns");
    std::vector<double> values(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const auto c = cells[k];
      const auto r = std::from_chars(c.data(), c.data() + c.size(), values[k]);
      require(r.ec == std::errc{} && r.ptr == c.data() + c.size() && std::isfinite(values[k]),
              "CSV table '", path.string(), "' line ", number, ": '", c, "' in column '", names[k],
              "' is not a finite number");
    }
    t.append(std::move(values));
  }
  return t;
}

}  // namespace lbdem::io
