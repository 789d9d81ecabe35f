#pragma once
// Output of CG fields through lbdem::io: CSV (one row per RVE per snapshot, header row) and VTK
// image data (.vti, one cell per RVE, physical units). This is the one cg header that uses
// lbdem::io; the umbrella cg.hpp does not include it, so the module itself needs core only.
// Undefined values are written as 0 with the RVE's `flags` word (bits of cg::Undefined) next to
// them; averaged tables carry per-value definedness, written as `defined_<field>` 0/1 columns.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lbdem/cg/grid.hpp"
#include "lbdem/cg/table.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/vtk.hpp"

namespace lbdem::cg {

/// CSV of field tables: columns t, index per axis, RVE centre per axis, flags, fields.
template <int D>
class FieldCsv {
 public:
  FieldCsv(std::filesystem::path path, const Grid<D>& grid) : path_(std::move(path)), grid_(grid) {}

  void write(double t, const FieldTable& table) {
    require(table.n == grid_.size(), "cg::FieldCsv: table has ", table.n, " RVEs, the grid ",
            grid_.size());
    const bool per_value = !table.missing.empty();
    const char* ax = "xyz";
    if (!csv_) {
      std::vector<std::string> header{"t"};
      for (int a = 0; a < D; ++a) header.push_back(std::string("i") + ax[a]);
      for (int a = 0; a < D; ++a) header.emplace_back(1, ax[a]);
      header.emplace_back("flags");
      for (const auto& n : table.names) header.push_back(n);
      if (per_value)
        for (const auto& n : table.names) header.push_back("defined_" + n);
      columns_ = table.names;
      csv_.emplace(path_, std::move(header));
    }
    require(table.names == columns_, "cg::FieldCsv: ", path_.string(),
            ": the fields differ from the first table written");
    std::vector<double> row;
    for (index_t c = 0; c < table.n; ++c) {
      row.clear();
      const auto ijk = grid_.cell(c);
      row.push_back(t);
      for (int a = 0; a < D; ++a) row.push_back(static_cast<double>(ijk[a]));
      for (int a = 0; a < D; ++a) row.push_back(grid_.centre(a, ijk[a]));
      row.push_back(static_cast<double>(table.flags[c]));
      for (index_t k = 0; k < table.columns(); ++k) row.push_back(table.at(k, c));
      if (per_value)
        for (index_t k = 0; k < table.columns(); ++k) row.push_back(table.defined(k, c) ? 1 : 0);
      csv_->row(row);
    }
  }

 private:
  std::filesystem::path path_;
  Grid<D> grid_;
  std::optional<io::CsvWriter> csv_;
  std::vector<std::string> columns_;
};

/// .vti with one cell per RVE (an unresolved axis is one cell across the domain): every field as
/// a cell scalar, the velocity also as a vector, and the flags as UInt32.
template <int D>
void write_vti(const std::filesystem::path& path, const Grid<D>& g, const FieldTable& table,
               const io::VtkOptions& opt = {}) {
  std::array<index_t, 3> n{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0}, spacing{1, 1, 1};
  for (int a = 0; a < D; ++a) {
    n[static_cast<std::size_t>(a)] = g.n[a];
    origin[static_cast<std::size_t>(a)] = g.lo[a];
    spacing[static_cast<std::size_t>(a)] = g.h[a];
  }
  io::ImageData img(io::Centering::cell, n, origin, spacing);
  img.cell_scalar("flags", table.flags.data());
  for (index_t k = 0; k < table.columns(); ++k)
    img.cell_scalar(table.names[k], table.data.data() + k * table.n);
  if (const index_t vx = table.find("vx"); vx >= 0) {
    std::array<const double*, 3> v{nullptr, nullptr, nullptr};
    for (int a = 0; a < D; ++a)
      v[static_cast<std::size_t>(a)] = table.data.data() + (vx + a) * table.n;
    img.cell_vector("velocity", v);
  }
  img.write(path, opt);
}

}  // namespace lbdem::cg
