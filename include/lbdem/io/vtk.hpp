#pragma once
// VTK XML output for ParaView: `.vti` image data (fluid and CG grids), `.vtp` poly data
// (particles as points with per-point arrays) and `.pvd` time series.
//
//   io::ImageData img(io::Centering::point, {nx, ny, nz}, origin, {dx, dx, dx});
//   img.scalar("density", rho.data()).vector("velocity", {ux.data(), uy.data(), uz.data()});
//   img.write(dir / "fluid_000100.vti");                 // appended raw binary (the default)
//
//   io::PolyData parts(n);
//   parts.points({x.data(), y.data(), z.data()}).scalar("radius", r.data()).scalar("id",
//   id.data()); parts.write(dir / "particles_000100.vtp", {io::VtkFormat::ascii});
//
//   io::PvdWriter series(dir / "fluid.pvd");
//   series.add(t, dir / "fluid_000100.vti");  // rewrites fluid.pvd: valid after every step
//
// The writers only *view* the caller's arrays (no copy until write()): keep them alive and
// unchanged until then. Arrays are x-fastest (index = x + nx (y + ny z)), scalars one value per
// point/cell, vectors either interleaved (xyzxyz…) or one pointer per component (structure of
// arrays, a null pointer writes zeros there). Vectors are always written with 3 components (2D
// data gets a zero z) because ParaView's glyph and stream filters expect that. Values are written
// as given: physical units are the caller's job (units::Converter). float arrays are written as
// Float32, double as Float64, integers by their type (Int32, Int64, UInt8, UInt32, UInt64).
//
// Formats and encodings: vtk_encoding.hpp.
#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/io/vtk_encoding.hpp"

namespace lbdem::io {

/// A uniform grid (VTK ImageData, `.vti`) with point and/or cell arrays.
class ImageData {
 public:
  /// `n` = number of points per axis (Centering::point; origin = the first point) or number of
  /// cells per axis (Centering::cell; origin = the lower corner of the first cell). An axis of
  /// size 1 is a collapsed (flat) axis: {nx, ny, 1} is 2D data in either centering.
  ImageData(Centering centering, std::array<index_t, 3> n,
            std::array<double, 3> origin = {0.0, 0.0, 0.0},
            std::array<double, 3> spacing = {1.0, 1.0, 1.0})
      : centering_(centering), n_(n), origin_(origin), spacing_(spacing) {
    for (int a = 0; a < 3; ++a) {
      require(n[static_cast<std::size_t>(a)] >= 1, "VTK image size along axis ", a, " is ",
              n[static_cast<std::size_t>(a)], ", must be >= 1");
      require(spacing[static_cast<std::size_t>(a)] > 0.0, "VTK image spacing along axis ", a,
              " is ", spacing[static_cast<std::size_t>(a)], ", must be > 0");
    }
  }

  /// Extent in points: [0, n-1] per axis for point centering, [0, n] for cells (0 if flat).
  [[nodiscard]] std::array<index_t, 3> point_dims() const {
    std::array<index_t, 3> d{};
    for (std::size_t a = 0; a < 3; ++a) {
      d[a] = (centering_ == Centering::cell && n_[a] > 1) ? n_[a] + 1 : n_[a];
    }
    return d;
  }
  [[nodiscard]] index_t point_count() const {
    const auto d = point_dims();
    return d[0] * d[1] * d[2];
  }
  [[nodiscard]] index_t cell_count() const {
    index_t c = 1;
    const auto d = point_dims();
    for (std::size_t a = 0; a < 3; ++a) c *= d[a] > 1 ? d[a] - 1 : 1;
    return c;
  }

  /// A scalar on the grid's own centering (points or cells).
  template <VtkScalar T>
  ImageData& scalar(std::string name, const T* data) {
    return centering_ == Centering::point ? point_scalar(std::move(name), data)
                                          : cell_scalar(std::move(name), data);
  }
  /// A vector on the grid's own centering, interleaved with 2 or 3 components.
  template <VtkScalar T>
  ImageData& vector(std::string name, const T* data, int components) {
    return centering_ == Centering::point ? point_vector(std::move(name), data, components)
                                          : cell_vector(std::move(name), data, components);
  }
  /// A vector on the grid's own centering, one array per component (null = zero). Overloads
  /// rather than a template so that a braced list {ux, uy, uz} works.
  ImageData& vector(std::string name, std::array<const double*, 3> soa) {
    return centering_ == Centering::point ? point_vector(std::move(name), soa)
                                          : cell_vector(std::move(name), soa);
  }
  ImageData& vector(std::string name, std::array<const float*, 3> soa) {
    return centering_ == Centering::point ? point_vector(std::move(name), soa)
                                          : cell_vector(std::move(name), soa);
  }
  /// A general interleaved array with any number of components (e.g. a 3x3 tensor = 9).
  template <VtkScalar T>
  ImageData& array(std::string name, const T* data, int components) {
    auto& dst = centering_ == Centering::point ? point_ : cell_;
    const index_t n = centering_ == Centering::point ? point_count() : cell_count();
    detail::check_unique(dst, name);
    dst.push_back(detail::interleaved(std::move(name), data, components, components, n));
    return *this;
  }

  template <VtkScalar T>
  ImageData& point_scalar(std::string name, const T* data) {
    detail::check_unique(point_, name);
    point_.push_back(detail::interleaved(std::move(name), data, 1, 1, point_count()));
    return *this;
  }
  template <VtkScalar T>
  ImageData& point_vector(std::string name, const T* data, int components) {
    detail::check_unique(point_, name);
    point_.push_back(detail::interleaved(std::move(name), data, components, 3, point_count()));
    return *this;
  }
  ImageData& point_vector(std::string name, std::array<const double*, 3> soa) {
    return point_vector_soa(std::move(name), soa);
  }
  ImageData& point_vector(std::string name, std::array<const float*, 3> soa) {
    return point_vector_soa(std::move(name), soa);
  }
  template <VtkScalar T>
  ImageData& cell_scalar(std::string name, const T* data) {
    detail::check_unique(cell_, name);
    cell_.push_back(detail::interleaved(std::move(name), data, 1, 1, cell_count()));
    return *this;
  }
  template <VtkScalar T>
  ImageData& cell_vector(std::string name, const T* data, int components) {
    detail::check_unique(cell_, name);
    cell_.push_back(detail::interleaved(std::move(name), data, components, 3, cell_count()));
    return *this;
  }
  ImageData& cell_vector(std::string name, std::array<const double*, 3> soa) {
    return cell_vector_soa(std::move(name), soa);
  }
  ImageData& cell_vector(std::string name, std::array<const float*, 3> soa) {
    return cell_vector_soa(std::move(name), soa);
  }

  /// Writes the `.vti` file (parent directories are created).
  void write(const std::filesystem::path& path, const VtkOptions& opt = {}) const {
    std::ofstream os = detail::open_output(path);
    write(os, opt);
    detail::close_output(os, path);
  }
  void write(std::ostream& os, const VtkOptions& opt = {}) const {
    const auto d = point_dims();
    std::string extent;
    for (std::size_t a = 0; a < 3; ++a) {
      extent += (a ? " 0 " : "0 ") + std::to_string(d[a] - 1);
    }
    detail::ArrayWriter w(opt);
    detail::write_header(os, "ImageData", opt);
    os << "  <ImageData WholeExtent=\"" << extent << "\" Origin=\"" << detail::num(origin_[0])
       << ' ' << detail::num(origin_[1]) << ' ' << detail::num(origin_[2]) << "\" Spacing=\""
       << detail::num(spacing_[0]) << ' ' << detail::num(spacing_[1]) << ' '
       << detail::num(spacing_[2]) << "\">\n"
       << "    <Piece Extent=\"" << extent << "\">\n";
    detail::write_arrays(os, "PointData", point_, w);
    detail::write_arrays(os, "CellData", cell_, w);
    os << "    </Piece>\n  </ImageData>\n";
    w.finish(os);
    os << "</VTKFile>\n";
  }

 private:
  template <VtkScalar T>
  ImageData& point_vector_soa(std::string name, const std::array<const T*, 3>& soa) {
    detail::check_unique(point_, name);
    point_.push_back(detail::soa3(std::move(name), soa, point_count()));
    return *this;
  }
  template <VtkScalar T>
  ImageData& cell_vector_soa(std::string name, const std::array<const T*, 3>& soa) {
    detail::check_unique(cell_, name);
    cell_.push_back(detail::soa3(std::move(name), soa, cell_count()));
    return *this;
  }

  Centering centering_;
  std::array<index_t, 3> n_;
  std::array<double, 3> origin_;
  std::array<double, 3> spacing_;
  std::vector<detail::VtkArrayView> point_;
  std::vector<detail::VtkArrayView> cell_;
};

/// Points with per-point arrays (VTK PolyData, `.vtp`): particles. Each point is also written as
/// a vertex cell so that ParaView draws it in every representation.
class PolyData {
 public:
  explicit PolyData(index_t n) : n_(n) {
    require(n >= 0, "VTK poly data needs a point count >= 0, got ", n);
  }

  [[nodiscard]] index_t size() const noexcept { return n_; }

  /// Positions, interleaved with `dim` = 2 or 3 coordinates per point (2D gets z = 0).
  template <VtkScalar T>
  requires std::is_floating_point_v<T> PolyData& points(const T* xyz, int dim) {
    points_ = detail::interleaved("Points", xyz, dim, 3, n_);
    has_points_ = true;
    return *this;
  }
  /// Positions, one array per coordinate (a null pointer writes zeros, e.g. z in 2D).
  PolyData& points(std::array<const double*, 3> soa) {
    points_ = detail::soa3("Points", soa, n_);
    has_points_ = true;
    return *this;
  }
  PolyData& points(std::array<const float*, 3> soa) {
    points_ = detail::soa3("Points", soa, n_);
    has_points_ = true;
    return *this;
  }
  /// Positions as an array of lbdem::Vec (Eigen fixed-size vectors).
  template <Real T, int D>
  PolyData& points(const Vec<T, D>* p) {
    static_assert(D == 2 || D == 3, "particle positions must be 2D or 3D");
    static_assert(sizeof(Vec<T, D>) == D * sizeof(T), "Vec must be densely packed to be viewed");
    return points(n_ == 0 ? nullptr : p->data(), D);
  }

  template <VtkScalar T>
  PolyData& scalar(std::string name, const T* data) {
    detail::check_unique(arrays_, name);
    arrays_.push_back(detail::interleaved(std::move(name), data, 1, 1, n_));
    return *this;
  }
  template <VtkScalar T>
  PolyData& vector(std::string name, const T* data, int components) {
    detail::check_unique(arrays_, name);
    arrays_.push_back(detail::interleaved(std::move(name), data, components, 3, n_));
    return *this;
  }
  PolyData& vector(std::string name, std::array<const double*, 3> soa) {
    return vector_soa(std::move(name), soa);
  }
  PolyData& vector(std::string name, std::array<const float*, 3> soa) {
    return vector_soa(std::move(name), soa);
  }
  template <Real T, int D>
  PolyData& vector(std::string name, const Vec<T, D>* v) {
    static_assert(D == 2 || D == 3, "vectors must be 2D or 3D");
    static_assert(sizeof(Vec<T, D>) == D * sizeof(T), "Vec must be densely packed to be viewed");
    return vector(std::move(name), n_ == 0 ? nullptr : v->data(), D);
  }
  /// A general interleaved array (any number of components, e.g. a per-particle stress = 9).
  template <VtkScalar T>
  PolyData& array(std::string name, const T* data, int components) {
    detail::check_unique(arrays_, name);
    arrays_.push_back(detail::interleaved(std::move(name), data, components, components, n_));
    return *this;
  }

  void write(const std::filesystem::path& path, const VtkOptions& opt = {}) const {
    std::ofstream os = detail::open_output(path);
    write(os, opt);
    detail::close_output(os, path);
  }
  void write(std::ostream& os, const VtkOptions& opt = {}) const {
    require(has_points_ || n_ == 0, "VTK poly data with ", n_, " points: call points() first");
    detail::ArrayWriter w(opt);
    detail::write_header(os, "PolyData", opt);
    os << "  <PolyData>\n    <Piece NumberOfPoints=\"" << n_ << "\" NumberOfVerts=\"" << n_
       << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    detail::write_arrays(os, "PointData", arrays_, w);
    os << "      <Points>\n";
    // No points: an empty, typed array keeps the file valid.
    const auto none = detail::interleaved<double>("Points", nullptr, 3, 3, 0);
    w.data_array(os, has_points_ ? points_ : none, "        ");
    os << "      </Points>\n      <Verts>\n";
    // Vertex cells: connectivity 0..n-1, offsets 1..n (one point per cell).
    std::vector<std::int64_t> connectivity(static_cast<std::size_t>(n_));
    std::vector<std::int64_t> offsets(static_cast<std::size_t>(n_));
    for (index_t i = 0; i < n_; ++i) {
      connectivity[static_cast<std::size_t>(i)] = i;
      offsets[static_cast<std::size_t>(i)] = i + 1;
    }
    const auto conn = owned_view("connectivity", std::move(connectivity));
    const auto offs = owned_view("offsets", std::move(offsets));
    w.data_array(os, conn, "        ");
    w.data_array(os, offs, "        ");
    os << "      </Verts>\n    </Piece>\n  </PolyData>\n";
    w.finish(os);
    os << "</VTKFile>\n";
  }

 private:
  template <VtkScalar T>
  PolyData& vector_soa(std::string name, const std::array<const T*, 3>& soa) {
    detail::check_unique(arrays_, name);
    arrays_.push_back(detail::soa3(std::move(name), soa, n_));
    return *this;
  }
  static detail::VtkArrayView owned_view(std::string name, std::vector<std::int64_t> data) {
    detail::VtkArrayView v;
    v.owned = std::move(data);
    v.name = std::move(name);
    v.type = detail::VtkType::int64;
    v.components = 1;
    v.tuples = static_cast<index_t>(v.owned.size());
    v.comp = {v.owned.empty() ? nullptr : v.owned.data()};
    v.stride = {1};
    return v;
  }

  index_t n_;
  bool has_points_ = false;
  detail::VtkArrayView points_;
  std::vector<detail::VtkArrayView> arrays_;
};

/// A `.pvd` collection: a time series of dataset files for ParaView. The file is rewritten on
/// every add(), so it is complete even if the run stops early.
class PvdWriter {
 public:
  explicit PvdWriter(std::filesystem::path pvd) : path_(std::move(pvd)) {
    require(!path_.empty(), "PVD path is empty");
    write();
  }

  /// Adds `file` (the path it was written to, absolute or relative to the working directory)
  /// at physical time `time`; it is stored relative to the .pvd's folder. `part` distinguishes
  /// several datasets of one time step.
  void add(double time, const std::filesystem::path& file, int part = 0) {
    require(std::isfinite(time), "PVD time must be finite, got ", time);
    const auto dir = std::filesystem::absolute(path_).parent_path();
    const auto rel = std::filesystem::absolute(file).lexically_normal().lexically_relative(dir);
    entries_.push_back({time, part, rel.empty() ? file.generic_string() : rel.generic_string()});
    write();
  }
  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  struct Entry {
    double time;
    int part;
    std::string file;
  };
  void write() const {
    std::ofstream os = detail::open_output(path_);
    os << "<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\""
       << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian")
       << "\">\n  <Collection>\n";
    for (const Entry& e : entries_) {
      os << "    <DataSet timestep=\"" << detail::num(e.time) << "\" group=\"\" part=\"" << e.part
         << "\" file=\"" << detail::xml_escape(e.file) << "\"/>\n";
    }
    os << "  </Collection>\n</VTKFile>\n";
    detail::close_output(os, path_);
  }

  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace lbdem::io
