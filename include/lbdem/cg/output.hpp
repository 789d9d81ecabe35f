#pragma once
// Output of CG fields: CSV (one row per RVE per snapshot, header row) and VTK image data (.vti,
// cell data on the RVE grid). A thin layer kept separate so that it can move onto lbdem::io.
// Undefined values are written as 0 with the RVE's `flags` word (bits of cg::Undefined) next to
// them; averaged tables carry per-value definedness, written as a `defined_<field>` 0/1 column
// only where some value is missing.
#include <cstdint>
#include <fstream>
#include <string>

#include "lbdem/cg/grid.hpp"
#include "lbdem/cg/table.hpp"

namespace lbdem::cg {

/// CSV of field tables: columns t, index per axis, RVE centre per axis, flags, fields.
template <int D>
class FieldCsv {
 public:
  FieldCsv(const std::string& path, const Grid<D>& grid) : out_(path), grid_(grid) {
    require(out_.good(), "cg: cannot write '", path, "'");
    out_.precision(12);
  }

  void write(double t, const FieldTable& table) {
    require(table.n == grid_.size(), "cg::FieldCsv: table has ", table.n, " RVEs, the grid ",
            grid_.size());
    const bool per_value = !table.missing.empty();
    const char* ax = "xyz";
    if (!header_) {
      out_ << "t";
      for (int a = 0; a < D; ++a) out_ << ",i" << ax[a];
      for (int a = 0; a < D; ++a) out_ << ',' << ax[a];
      out_ << ",flags";
      for (const auto& n : table.names) out_ << ',' << n;
      if (per_value)
        for (const auto& n : table.names) out_ << ",defined_" << n;
      out_ << '\n';
      header_ = true;
    }
    for (index_t c = 0; c < table.n; ++c) {
      const auto ijk = grid_.cell(c);
      out_ << t;
      for (int a = 0; a < D; ++a) out_ << ',' << ijk[a];
      for (int a = 0; a < D; ++a) out_ << ',' << grid_.centre(a, ijk[a]);
      out_ << ',' << table.flags[c];
      for (index_t k = 0; k < table.columns(); ++k) out_ << ',' << table.at(k, c);
      if (per_value)
        for (index_t k = 0; k < table.columns(); ++k) out_ << ',' << (table.defined(k, c) ? 1 : 0);
      out_ << '\n';
    }
  }

 private:
  std::ofstream out_;
  Grid<D> grid_;
  bool header_ = false;
};

/// .vti with one cell per RVE (unresolved axes: one cell across the domain), physical units.
template <int D>
void write_vti(const std::string& path, const Grid<D>& g, const FieldTable& table) {
  std::ofstream out(path);
  require(out.good(), "cg: cannot write '", path, "'");
  out.precision(12);
  const index_t nz = D == 3 ? g.n[2] : 1;
  const double oz = D == 3 ? g.lo[2] : 0, hz = D == 3 ? g.h[2] : 1;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n"
      << "<ImageData WholeExtent=\"0 " << g.n[0] << " 0 " << g.n[1] << " 0 " << nz << "\" Origin=\""
      << g.lo[0] << ' ' << g.lo[1] << ' ' << oz << "\" Spacing=\"" << g.h[0] << ' ' << g.h[1] << ' '
      << hz << "\">\n"
      << "<Piece Extent=\"0 " << g.n[0] << " 0 " << g.n[1] << " 0 " << nz << "\">\n<CellData>\n";
  out << "<DataArray type=\"UInt32\" Name=\"flags\" format=\"ascii\">\n";
  for (index_t c = 0; c < table.n; ++c) out << table.flags[c] << (c % 16 == 15 ? '\n' : ' ');
  out << "\n</DataArray>\n";
  for (index_t k = 0; k < table.columns(); ++k) {
    out << "<DataArray type=\"Float64\" Name=\"" << table.names[k] << "\" format=\"ascii\">\n";
    for (index_t c = 0; c < table.n; ++c) out << table.at(k, c) << (c % 8 == 7 ? '\n' : ' ');
    out << "\n</DataArray>\n";
  }
  out << "</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
}

}  // namespace lbdem::cg
