#include "lbdem/io/vtk.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lbdem/io/series.hpp"
#include "lbdem/io/vtk_reader.hpp"
#include "test_helpers.hpp"

namespace {

using lbdem::index_t;
using lbdem::InputError;
using lbdem::io::Centering;
using lbdem::io::ImageData;
using lbdem::io::PolyData;
using lbdem::io::PvdWriter;
using lbdem::io::read_vtk;
using lbdem::io::VtkCompression;
using lbdem::io::VtkFormat;
using lbdem::io::VtkHeaderType;
using lbdem::io::VtkOptions;

// Every format: ascii; inline binary and appended raw, each with UInt64 and UInt32 headers,
// uncompressed and (where this build has zlib) zlib-compressed in blocks small enough that the
// arrays span several (block sizes 64 and 7: the last block partial, and of odd length).
std::vector<VtkOptions> make_formats() {
  std::vector<VtkOptions> f = {{VtkFormat::ascii, VtkHeaderType::uint64}};
  for (const VtkFormat fmt : {VtkFormat::binary, VtkFormat::appended}) {
    for (const VtkHeaderType h : {VtkHeaderType::uint64, VtkHeaderType::uint32}) {
      f.push_back({fmt, h});
      if (lbdem::io::vtk_zlib_available) {
        f.push_back({fmt, h, VtkCompression::zlib, 6, 64});
        f.push_back({fmt, h, VtkCompression::zlib, 1, 7});
      }
    }
  }
  return f;
}
const std::vector<VtkOptions> all_formats = make_formats();

std::string name_of(const VtkOptions& o) {
  if (o.format == VtkFormat::ascii) return "ascii";
  std::string s = o.format == VtkFormat::binary ? "bin" : "app";
  s += o.header == VtkHeaderType::uint32 ? "32" : "64";
  if (o.compression == VtkCompression::zlib) s += "_z" + std::to_string(o.block_size);
  return s;
}

TEST(Base64, Rfc4648Vectors) {
  for (const auto& [in, out] :
       std::vector<std::pair<std::string, std::string>>{{"", ""},
                                                        {"f", "Zg=="},
                                                        {"fo", "Zm8="},
                                                        {"foo", "Zm9v"},
                                                        {"foob", "Zm9vYg=="},
                                                        {"fooba", "Zm9vYmE="},
                                                        {"foobar", "Zm9vYmFy"}}) {
    std::ostringstream os;
    lbdem::io::detail::Base64Stream b(os);
    b.put(reinterpret_cast<const unsigned char*>(in.data()), in.size());
    b.finish();
    EXPECT_EQ(os.str(), out);
    const auto back = lbdem::io::detail::base64_decode(out);
    EXPECT_EQ(std::string(back.begin(), back.end()), in);
  }
}

TEST(Base64, ChunkedInputGivesTheSameText) {
  std::string data(100000, '\0');
  for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<char>((k * 7919) % 251);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  std::ostringstream whole;
  {
    lbdem::io::detail::Base64Stream b(whole);
    b.put(bytes, data.size());
    b.finish();
  }
  for (std::size_t chunk : {1, 2, 4, 5, 8, 4097}) {
    std::ostringstream parts;
    lbdem::io::detail::Base64Stream b(parts);
    for (std::size_t k = 0; k < data.size(); k += chunk) {
      b.put(bytes + k, std::min(chunk, data.size() - k));
    }
    b.finish();
    EXPECT_EQ(parts.str(), whole.str()) << chunk;
  }
  const auto back = lbdem::io::detail::base64_decode(whole.str());
  EXPECT_EQ(std::string(back.begin(), back.end()), data);
}

TEST(ImageData, PointDataRoundTripsInEveryFormat) {
  // 4 x 3 x 2 points, x fastest; density double, velocity float as separate components.
  const index_t nx = 4, ny = 3, nz = 2, n = nx * ny * nz;
  std::vector<double> rho(n);
  std::vector<float> ux(n), uy(n), uz(n);
  std::vector<std::int32_t> flag(n);
  std::vector<std::uint8_t> solid(n);
  std::vector<std::uint64_t> big(n);
  for (index_t i = 0; i < n; ++i) {
    rho[i] = 1.0 + 1e-3 * static_cast<double>(i) / 3.0;  // not representable in short decimals
    ux[i] = 0.1F * static_cast<float>(i);
    uy[i] = -0.5F * static_cast<float>(i % nx);
    uz[i] = static_cast<float>(i / (nx * ny));
    flag[i] = static_cast<std::int32_t>(i % 3) - 1;
    solid[i] = static_cast<std::uint8_t>(i % 2 == 0 ? 255 : 0);
    big[i] = (std::uint64_t{1} << 52) + static_cast<std::uint64_t>(i);
  }
  const auto dir = lbdem_io_test::scratch_dir();
  for (const auto& opt : all_formats) {
    const auto path = dir / ("grid_" + name_of(opt) + ".vti");
    ImageData img(Centering::point, {nx, ny, nz}, {0.5, -1.0, 2.0}, {0.1, 0.1, 0.25});
    img.scalar("density", rho.data())
        .vector("velocity", {ux.data(), uy.data(), uz.data()})
        .point_scalar("flag", flag.data())
        .scalar("solid", solid.data())
        .scalar("big", big.data());
    img.write(path, opt);

    const auto f = read_vtk(path);
    EXPECT_EQ(f.type(), "ImageData");
    EXPECT_EQ(f.root.attribute("version"), "1.0");
    EXPECT_EQ(f.dataset().attribute("WholeExtent"), "0 3 0 2 0 1");
    EXPECT_EQ(f.piece().attribute("Extent"), "0 3 0 2 0 1");
    EXPECT_EQ(f.dataset().attribute("Origin"), "0.5 -1 2");
    EXPECT_EQ(f.dataset().attribute("Spacing"), "0.1 0.1 0.25");
    EXPECT_EQ(f.piece().child("PointData").attribute("Scalars"), "density");
    EXPECT_EQ(f.piece().child("PointData").attribute("Vectors"), "velocity");
    EXPECT_FALSE(f.piece().has_child("CellData"));

    const auto& d = f.array("PointData", "density");
    EXPECT_EQ(d.type, "Float64");
    ASSERT_EQ(d.values.size(), static_cast<std::size_t>(n));
    for (index_t i = 0; i < n; ++i) EXPECT_EQ(d.values[i], rho[i]) << name_of(opt) << " " << i;

    const auto& v = f.array("PointData", "velocity");
    EXPECT_EQ(v.type, "Float32");
    ASSERT_EQ(v.components, 3);
    ASSERT_EQ(v.tuples(), static_cast<std::size_t>(n));
    for (index_t i = 0; i < n; ++i) {
      EXPECT_EQ(v.values[3 * i + 0], static_cast<double>(ux[i]));
      EXPECT_EQ(v.values[3 * i + 1], static_cast<double>(uy[i]));
      EXPECT_EQ(v.values[3 * i + 2], static_cast<double>(uz[i]));
    }
    const auto& fl = f.array("PointData", "flag");
    EXPECT_EQ(fl.type, "Int32");
    for (index_t i = 0; i < n; ++i) EXPECT_EQ(fl.values[i], flag[i]);
    EXPECT_EQ(f.array("PointData", "solid").type, "UInt8");
    EXPECT_EQ(f.array("PointData", "big").type, "UInt64");
    for (index_t i = 0; i < n; ++i) {
      EXPECT_EQ(f.array("PointData", "solid").values[i], solid[i]);
      EXPECT_EQ(f.array("PointData", "big").values[i], static_cast<double>(big[i]));
    }
  }
}

TEST(ImageData, TwoDimensionalCellDataIsFlatWithPaddedVectors) {
  // 3 x 2 cells in 2D: points 4 x 3 x 1, extent "0 3 0 2 0 0", 6 cells.
  const index_t nx = 3, ny = 2;
  std::vector<double> p = {1, 2, 3, 4, 5, 6};
  std::vector<double> u2 = {1, 10, 2, 20, 3, 30, 4, 40, 5, 50, 6, 60};  // interleaved (ux, uy)
  std::vector<float> stress(9 * 6);
  for (std::size_t k = 0; k < stress.size(); ++k) stress[k] = static_cast<float>(k) * 0.5F;
  ImageData img(Centering::cell, {nx, ny, 1}, {0, 0, 0}, {2e-4, 2e-4, 2e-4});
  EXPECT_EQ(img.cell_count(), 6);
  EXPECT_EQ(img.point_count(), 12);
  img.scalar("pressure", p.data())
      .vector("velocity", u2.data(), 2)
      .array("stress", stress.data(), 9);
  const auto dir = lbdem_io_test::scratch_dir();
  for (const auto& opt : all_formats) {
    const auto path = dir / ("cells_" + name_of(opt) + ".vti");
    img.write(path, opt);
    const auto f = read_vtk(path);
    EXPECT_EQ(f.dataset().attribute("WholeExtent"), "0 3 0 2 0 0");
    EXPECT_EQ(f.dataset().attribute("Spacing"), "2e-04 2e-04 2e-04");
    EXPECT_FALSE(f.piece().has_child("PointData"));
    EXPECT_EQ(f.array("CellData", "pressure").values, p);
    const auto& v = f.array("CellData", "velocity");
    ASSERT_EQ(v.components, 3);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(v.values[3 * i], u2[2 * i]);
      EXPECT_EQ(v.values[3 * i + 1], u2[2 * i + 1]);
      EXPECT_EQ(v.values[3 * i + 2], 0.0);
    }
    const auto& s = f.array("CellData", "stress");
    EXPECT_EQ(s.components, 9);
    ASSERT_EQ(s.values.size(), stress.size());
    for (std::size_t k = 0; k < stress.size(); ++k) EXPECT_EQ(s.values[k], stress[k]);
  }
}

TEST(ImageData, ThreeDimensionalCellExtentAndMixedCentering) {
  ImageData img(Centering::cell, {2, 3, 4});
  EXPECT_EQ(img.cell_count(), 24);
  EXPECT_EQ(img.point_count(), 3 * 4 * 5);
  std::vector<double> c(24, 1.0), pt(60, 2.0);
  img.scalar("c", c.data()).point_scalar("pt", pt.data());
  std::ostringstream os;
  img.write(os, {VtkFormat::ascii});
  const auto f = lbdem::io::parse_vtk(os.str());
  EXPECT_EQ(f.dataset().attribute("WholeExtent"), "0 2 0 3 0 4");
  EXPECT_EQ(f.array("CellData", "c").values.size(), 24U);
  EXPECT_EQ(f.array("PointData", "pt").values.size(), 60U);
}

TEST(ImageData, BadInputIsRejected) {
  std::vector<double> a(8);
  EXPECT_THROW(ImageData(Centering::point, {0, 2, 2}), InputError);
  try {
    ImageData(Centering::point, {2, 2, 2}, {0, 0, 0}, {1, -1, 1});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lbdem: VTK image spacing along axis 1 is -1, must be > 0");
  }
  ImageData img(Centering::point, {2, 2, 2});
  img.scalar("a", a.data());
  try {
    img.scalar("a", a.data());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lbdem: VTK array 'a' added twice");
  }
  EXPECT_THROW(img.scalar("b", static_cast<const double*>(nullptr)), InputError);
  EXPECT_THROW(img.vector("v", a.data(), 4), InputError);
  EXPECT_THROW(img.vector("w", {static_cast<const double*>(nullptr), nullptr, nullptr}),
               InputError);
}

TEST(PolyData, ParticlesWithArraysAndVertexCells) {
  const index_t n = 5;
  std::vector<double> x(n), y(n), z(n), r(n);
  std::vector<lbdem::Vec<double, 3>> v(n);
  std::vector<float> omega(3 * n);
  std::vector<index_t> id(n);
  for (index_t i = 0; i < n; ++i) {
    x[i] = 0.01 * static_cast<double>(i);
    y[i] = -0.02 * static_cast<double>(i);
    z[i] = 1.0 / (1.0 + static_cast<double>(i));
    r[i] = 1.5e-3 + 1e-6 * static_cast<double>(i);
    v[i] = {static_cast<double>(i), 2.0 * static_cast<double>(i), -1.0};
    omega[3 * i] = 0.25F * static_cast<float>(i);
    id[i] = 1000 + i;
  }
  const auto dir = lbdem_io_test::scratch_dir();
  for (const auto& opt : all_formats) {
    const auto path = dir / ("p_" + name_of(opt) + ".vtp");
    PolyData pd(n);
    pd.points({x.data(), y.data(), z.data()})
        .scalar("radius", r.data())
        .vector("velocity", v.data())
        .vector("omega", omega.data(), 3)
        .scalar("id", id.data());
    pd.write(path, opt);
    const auto f = read_vtk(path);
    EXPECT_EQ(f.type(), "PolyData");
    EXPECT_EQ(f.piece().attribute("NumberOfPoints"), "5");
    EXPECT_EQ(f.piece().attribute("NumberOfVerts"), "5");
    const auto& pts = f.array("Points", "Points");
    ASSERT_EQ(pts.components, 3);
    for (index_t i = 0; i < n; ++i) {
      EXPECT_EQ(pts.values[3 * i], x[i]);
      EXPECT_EQ(pts.values[3 * i + 1], y[i]);
      EXPECT_EQ(pts.values[3 * i + 2], z[i]);
      EXPECT_EQ(f.array("PointData", "radius").values[i], r[i]);
      EXPECT_EQ(f.array("PointData", "velocity").values[3 * i + 1], v[i].y());
      EXPECT_EQ(f.array("PointData", "omega").values[3 * i], omega[3 * i]);
      EXPECT_EQ(f.array("PointData", "id").values[i], static_cast<double>(id[i]));
      EXPECT_EQ(f.array("Verts", "connectivity").values[i], static_cast<double>(i));
      EXPECT_EQ(f.array("Verts", "offsets").values[i], static_cast<double>(i + 1));
    }
    EXPECT_EQ(f.array("PointData", "id").type, "Int64");
  }
}

TEST(PolyData, TwoDimensionalPointsGetZeroZ) {
  std::vector<lbdem::Vec<float, 2>> p = {{1.0F, 2.0F}, {3.0F, 4.0F}};
  PolyData pd(2);
  pd.points(p.data()).vector("u", p.data());
  std::ostringstream os;
  pd.write(os, {VtkFormat::binary});
  const auto f = lbdem::io::parse_vtk(os.str());
  EXPECT_EQ(f.array("Points", "Points").values, (std::vector<double>{1, 2, 0, 3, 4, 0}));
  EXPECT_EQ(f.array("Points", "Points").type, "Float32");
  EXPECT_EQ(f.array("PointData", "u").values, (std::vector<double>{1, 2, 0, 3, 4, 0}));
}

// Also the regression test of a UBSan finding (the sanitizer build runs it): the empty Points
// array offset a null pointer per component.
TEST(PolyData, EmptyAndMissingPoints) {
  PolyData empty(0);
  std::ostringstream os;
  empty.write(os, {VtkFormat::binary});
  const auto f = lbdem::io::parse_vtk(os.str());
  EXPECT_EQ(f.array("Points", "Points").values.size(), 0U);
  PolyData nopoints(3);
  try {
    nopoints.write(os);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lbdem: VTK poly data with 3 points: call points() first");
  }
  EXPECT_THROW(PolyData(-1), InputError);
}

// A restarted run's series lists the frames the interrupted run wrote, then numbers on.
TEST(Series, ResumesAfterTheFramesOnDisk) {
  const auto dir = lbdem_io_test::scratch_dir();
  lbdem::io::Series s(dir, "fluid", ".vti");
  const std::vector<double> earlier = {0.0, 0.5};
  s.resume(earlier);
  EXPECT_EQ(s.size(), 2U);
  EXPECT_EQ(s.next_path(), dir / "fluid_0002.vti");
  s.write(1.0, [](const std::filesystem::path& p) { std::ofstream(p) << "x"; });
  const std::string pvd = lbdem_io_test::slurp(dir / "fluid.pvd");
  for (const char* f : {"fluid_0000.vti", "fluid_0001.vti", "fluid_0002.vti"})
    EXPECT_NE(pvd.find(f), std::string::npos) << f;
  EXPECT_THROW(s.resume(earlier), InputError);  // only before the first write
}

TEST(PvdWriter, RewritesTheCollectionOnEveryAdd) {
  const auto dir = lbdem_io_test::scratch_dir();
  PvdWriter pvd(dir / "fluid.pvd");
  EXPECT_TRUE(std::filesystem::exists(dir / "fluid.pvd"));  // valid (empty) from the start
  pvd.add(0.0, dir / "fluid_000000.vti");
  auto f = read_vtk(dir / "fluid.pvd");
  EXPECT_EQ(f.type(), "Collection");
  EXPECT_EQ(f.root.child("Collection").children.size(), 1U);
  pvd.add(1.25e-3, dir / "vti" / "fluid_000100.vti", 1);
  f = read_vtk(dir / "fluid.pvd");
  const auto& c = f.root.child("Collection").children;
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c[0].attribute("timestep"), "0");
  EXPECT_EQ(c[0].attribute("file"), "fluid_000000.vti");  // relative to the .pvd's folder
  EXPECT_EQ(c[1].attribute("timestep"), "0.00125");
  EXPECT_EQ(c[1].attribute("file"), "vti/fluid_000100.vti");
  EXPECT_EQ(c[1].attribute("part"), "1");
  EXPECT_THROW(pvd.add(std::nan(""), "x.vti"), InputError);
}

// Files written by VTK 9.1's own vtkXMLImageDataWriter (binary, uncompressed; Debian
// python3-vtk9): our reader must agree with VTK's layout, UInt64 and UInt32 headers alike.
TEST(VtkReader, ReadsFilesWrittenByVtkItself) {
  for (const char* name : {"io_vtk9_written_u64.vti", "io_vtk9_written_u32.vti"}) {
    const auto f = read_vtk(std::filesystem::path(LBDEM_TEST_DATA_DIR) / name);
    EXPECT_EQ(f.dataset().attribute("WholeExtent"), "0 2 0 1 0 0");
    const auto& rho = f.array("PointData", "rho");
    ASSERT_EQ(rho.values.size(), 6U) << name;
    for (std::size_t i = 0; i < 6; ++i)
      EXPECT_EQ(rho.values[i], 1.0 / (3.0 + static_cast<double>(i)));
  }
}

// Appended raw and zlib-compressed files written by VTK 9.1 (tests/io/make_vtk9_samples.py, zlib
// blocks of 64 bytes: rho spans 3 blocks, u 4, the last partial): 5 x 4 points, rho = 1/(3 + i)
// as Float64, u = (i/2, -i/4, 0) as Float32.
TEST(VtkReader, ReadsAppendedAndCompressedFilesWrittenByVtkItself) {
  for (const char* name : {"io_vtk9_appended_raw_u64.vti", "io_vtk9_appended_zlib_u64.vti",
                           "io_vtk9_appended_zlib_u32.vti", "io_vtk9_binary_zlib_u64.vti"}) {
    const bool zlib = std::string(name).find("zlib") != std::string::npos;
    if (zlib && !lbdem::io::vtk_zlib_available) {
      EXPECT_THROW((void)read_vtk(std::filesystem::path(LBDEM_TEST_DATA_DIR) / name), InputError);
      continue;
    }
    const auto f = read_vtk(std::filesystem::path(LBDEM_TEST_DATA_DIR) / name);
    EXPECT_EQ(f.dataset().attribute("WholeExtent"), "0 4 0 3 0 0") << name;
    const auto& rho = f.array("PointData", "rho");
    ASSERT_EQ(rho.values.size(), 20U) << name;
    for (std::size_t i = 0; i < 20; ++i)
      EXPECT_EQ(rho.values[i], 1.0 / (3.0 + static_cast<double>(i))) << name << " " << i;
    const auto& u = f.array("PointData", "u");
    EXPECT_EQ(u.type, "Float32");
    ASSERT_EQ(u.components, 3);
    ASSERT_EQ(u.values.size(), 60U) << name;
    for (std::size_t i = 0; i < 20; ++i) {
      EXPECT_EQ(u.values[3 * i], 0.5 * static_cast<double>(i)) << name;
      EXPECT_EQ(u.values[3 * i + 1], -0.25 * static_cast<double>(i)) << name;
      EXPECT_EQ(u.values[3 * i + 2], 0.0) << name;
    }
  }
}

TEST(VtkOptions, AppendedRawIsTheDefaultAndItsLayoutIsVtks) {
  EXPECT_EQ(VtkOptions{}.format, VtkFormat::appended);
  std::vector<double> a = {1.5, -2.0};
  std::vector<std::int32_t> b = {7, 8};
  ImageData img(Centering::cell, {2, 1, 1});
  img.scalar("a", a.data()).scalar("b", b.data());
  std::ostringstream os;
  img.write(os);
  const std::string s = os.str();
  // Offsets count from the byte after '_': a's block is 8 + 16 bytes, so b starts at 24.
  EXPECT_NE(s.find(R"(<DataArray type="Float64" Name="a" NumberOfComponents="1" )"
                   R"(format="appended" offset="0"/>)"),
            std::string::npos);
  EXPECT_NE(s.find(R"(format="appended" offset="24"/>)"), std::string::npos);
  const auto us = s.find("<AppendedData encoding=\"raw\">\n   _");
  ASSERT_NE(us, std::string::npos);
  const std::size_t data = s.find('_', us) + 1;
  std::uint64_t n = 0;
  double v = 0;
  std::int32_t w = 0;
  std::memcpy(&n, s.data() + data, 8);
  EXPECT_EQ(n, 16U);
  std::memcpy(&v, s.data() + data + 8 + 8, 8);
  EXPECT_EQ(v, -2.0);
  std::memcpy(&n, s.data() + data + 24, 8);
  EXPECT_EQ(n, 8U);
  std::memcpy(&w, s.data() + data + 32 + 4, 4);
  EXPECT_EQ(w, 8);
  EXPECT_EQ(s.substr(data + 40), "\n  </AppendedData>\n</VTKFile>\n");
  EXPECT_EQ(s.find("compressor"), std::string::npos);
  // No array, no <AppendedData>.
  std::ostringstream bare;
  ImageData(Centering::cell, {2, 1, 1}).write(bare);
  EXPECT_EQ(bare.str().find("AppendedData"), std::string::npos);
  EXPECT_NO_THROW((void)lbdem::io::parse_vtk(bare.str()));
}

TEST(VtkOptions, ZlibHeaderListsTheBlocksAsVtkDoes) {
  if (!lbdem::io::vtk_zlib_available) GTEST_SKIP() << "built without zlib";
  std::vector<double> a(10);  // 80 bytes in blocks of 32: 3 blocks, the last of 16 bytes
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<double>(i) / 7.0;
  ImageData img(Centering::cell, {10, 1, 1});
  img.scalar("a", a.data());
  std::ostringstream os;
  img.write(os, {VtkFormat::appended, VtkHeaderType::uint32, VtkCompression::zlib, 9, 32});
  const std::string s = os.str();
  EXPECT_NE(s.find(R"(header_type="UInt32" compressor="vtkZLibDataCompressor">)"),
            std::string::npos);
  const std::size_t data = s.find('_', s.find("<AppendedData")) + 1;
  std::uint32_t h[6];
  std::memcpy(h, s.data() + data, sizeof h);
  EXPECT_EQ(h[0], 3U);
  EXPECT_EQ(h[1], 32U);
  EXPECT_EQ(h[2], 16U);
  EXPECT_EQ(data + 24 + h[3] + h[4] + h[5], s.find("\n  </AppendedData>"));
  EXPECT_EQ(lbdem::io::parse_vtk(s).array("CellData", "a").values, a);
}

TEST(VtkOptions, BadOptionsAreRejectedWithTheAllowedRange) {
  std::vector<double> a(4, 1.0);
  ImageData img(Centering::cell, {4, 1, 1});
  img.scalar("a", a.data());
  std::ostringstream os;
  auto message = [&](const VtkOptions& o) {
    try {
      img.write(os, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  if (!lbdem::io::vtk_zlib_available) {
    EXPECT_EQ(message({VtkFormat::appended, VtkHeaderType::uint64, VtkCompression::zlib}),
              "lbdem: VTK zlib compression was asked for, but lbdem was built without zlib "
              "(LBDEM_HAVE_ZLIB undefined; Debian: apt-get install zlib1g-dev, then reconfigure "
              "with -DLBDEM_WITH_ZLIB=ON)");
    return;
  }
  EXPECT_EQ(message({VtkFormat::ascii, VtkHeaderType::uint64, VtkCompression::zlib}),
            "lbdem: VTK zlib compression applies to the binary and appended formats, not to "
            "ascii");
  EXPECT_EQ(message({VtkFormat::binary, VtkHeaderType::uint64, VtkCompression::zlib, 10}),
            "lbdem: VTK zlib level is 10, allowed range [0, 9]");
  EXPECT_EQ(message({VtkFormat::appended, VtkHeaderType::uint64, VtkCompression::zlib, 1, 0}),
            "lbdem: VTK zlib block size is 0 bytes, allowed range [1, 2^30]");
}

TEST(VtkReader, RejectsCorruptAppendedAndCompressedData) {
  std::vector<double> a(40);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<double>(i);
  ImageData img(Centering::cell, {40, 1, 1});
  img.scalar("a", a.data());
  auto write = [&](const VtkOptions& o) {
    std::ostringstream os;
    img.write(os, o);
    return os.str();
  };
  auto error = [](const std::string& text) {
    try {
      (void)lbdem::io::parse_vtk(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string raw = write({});
  // Truncated data: the header claims 320 bytes.
  const std::size_t data = raw.find('_', raw.find("<AppendedData")) + 1;
  EXPECT_EQ(error(raw.substr(0, data + 100) + "\n  </AppendedData>\n</VTKFile>\n"),
            "lbdem: VTK array 'a': header at offset 0 says 320 bytes, only 95 present");
  std::string moved = raw;
  moved.replace(moved.find("offset=\"0\""), 10, "offset=\"9999\"");
  EXPECT_EQ(error(moved),
            "lbdem: VTK array 'a': offset 9999 is past the appended data (331 bytes)");
  moved = raw;
  moved.replace(moved.find("offset=\"0\""), 10, "offset=\"-1\"");
  EXPECT_EQ(error(moved), "lbdem: VTK array 'a': offset '-1' is not a non-negative integer");
  std::string base64 = raw;
  base64.replace(base64.find("encoding=\"raw\""), 14, "encoding=\"base64\"");
  EXPECT_EQ(error(base64),
            "lbdem: VTK file: <AppendedData encoding=\"base64\"> is not read; only "
            "encoding=\"raw\"");
  EXPECT_EQ(error(raw.substr(0, data + 20)), "lbdem: VTK file: <AppendedData> is not closed");
  if (!lbdem::io::vtk_zlib_available) return;
  std::string z = write({VtkFormat::appended, VtkHeaderType::uint64, VtkCompression::zlib, 6, 64});
  const std::size_t zd = z.find('_', z.find("<AppendedData")) + 1;
  z[zd + 8 * 8 + 3] = static_cast<char>(z[zd + 8 * 8 + 3] ^ 0x55);  // inside block 0
  EXPECT_NE(error(z).find("lbdem: VTK array 'a': block 0 does not inflate to 64 bytes"),
            std::string::npos)
      << error(z);
  std::string lz4 = write({VtkFormat::binary, VtkHeaderType::uint64, VtkCompression::zlib});
  lz4.replace(lz4.find("vtkZLibDataCompressor"), 21, "vtkLZ4DataCompressor");
  EXPECT_EQ(error(lz4),
            "lbdem: VTK file: compressor 'vtkLZ4DataCompressor' is not read; only "
            "vtkZLibDataCompressor");
}

TEST(VtkReader, RejectsMalformedFiles) {
  EXPECT_THROW((void)lbdem::io::parse_vtk("<VTKFile><ImageData></VTKFile>"), InputError);
  EXPECT_THROW((void)lbdem::io::parse_vtk("<Other/>"), InputError);
  EXPECT_THROW((void)read_vtk("/nonexistent/x.vti"), InputError);
}

std::string vtk_error(const std::string& text) {
  try {
    (void)lbdem::io::parse_vtk(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string one_array(const std::string& attributes, const std::string& data) {
  return "<VTKFile type=\"PolyData\"><PolyData><Piece><PointData><DataArray " + attributes + ">" +
         data + "</DataArray></PointData></Piece></PolyData></VTKFile>";
}

// Found by tests/fuzz/fuzz_vtk on its seed corpus: a subnormal value, which the ascii writer
// writes, made std::stod throw std::out_of_range (no InputError, no value). Now read exactly.
TEST(VtkReader, AsciiSubnormalsReadBack) {
  const double d = 6.32490805036443e-310;
  const float f = 1e-40F;
  std::vector<double> a = {d, -d, 4.9e-324};
  std::vector<float> b = {f, -f, 1.0F};
  PolyData pd(3);
  pd.points({a.data(), a.data(), a.data()}).scalar("a", a.data()).scalar("b", b.data());
  std::ostringstream os;
  pd.write(os, {VtkFormat::ascii});
  const auto file = lbdem::io::parse_vtk(os.str());
  EXPECT_EQ(file.array("PointData", "a").values, a);
  const auto& back = file.array("PointData", "b").values;
  ASSERT_EQ(back.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(static_cast<float>(back[k]), b[k]);
  EXPECT_EQ(lbdem::io::parse_vtk(one_array("type=\"Float64\" Name=\"p\"", "+1.5 -2 nan"))
                .array("PointData", "p")
                .values[0],
            1.5);
  EXPECT_NE(vtk_error(one_array("type=\"Float64\" Name=\"p\"", "1 2x")).find("'2x' is not a"),
            std::string::npos);
  EXPECT_NE(vtk_error(one_array("type=\"Float32\" Name=\"p\"", "1e39")).find("(out of range)"),
            std::string::npos);
}

// Found by tests/fuzz/fuzz_vtk (out of memory): an entity without its ';' at the end of a text
// or an attribute ("&quot") set the scan position to npos, which wrapped to 0 and looped forever.
TEST(VtkReader, EntityWithoutSemicolonIsAnError) {
  EXPECT_NE(vtk_error("<VTKFile a=\"&quot\"/>").find("'&' without its ';' in '&quot'"),
            std::string::npos)
      << vtk_error("<VTKFile a=\"&quot\"/>");
  EXPECT_NE(vtk_error("<VTKFile>x &amp</VTKFile>").find("without its ';'"), std::string::npos);
}

// Found while fuzzing the binary path (ASan: heap-buffer-overflow): a binary header of 2^64 - 8
// bytes wrapped `header size + bytes` to 0, so the size check passed and the decoder read past
// the data.
TEST(VtkReader, BinaryHeaderLongerThanItsDataIsAnError) {
  // base64 of the UInt64 header 0xFFFFFFFFFFFFFFF8 and 8 zero bytes.
  const std::string text = "+P////////8AAAAAAAAAAA==";
  const std::string e = vtk_error(
      "<VTKFile type=\"PolyData\" header_type=\"UInt64\"><PolyData><Piece><PointData>"
      "<DataArray type=\"Float64\" Name=\"a\" format=\"binary\">" +
      text + "</DataArray></PointData></Piece></PolyData></VTKFile>");
  EXPECT_NE(e.find("header says 18446744073709551608 bytes, only 8 present"), std::string::npos)
      << e;
}

// Found while fuzzing (UBSan: division by zero): NumberOfComponents="0" divided by zero in the
// whole-tuples check; text or a negative count is an error too.
TEST(VtkReader, ComponentCountMustBePositive) {
  for (const char* n : {"0", "-3", "two", "", "1x"}) {
    const std::string e = vtk_error(one_array(
        "type=\"Float64\" Name=\"a\" NumberOfComponents=\"" + std::string(n) + "\"", "1 2"));
    EXPECT_NE(e.find("is not an integer >= 1"), std::string::npos) << n << ": " << e;
  }
}

// Found while fuzzing (ASan: stack-overflow): elements nested 1e5 deep overflowed the stack of
// the recursive parser; nesting is limited to 256.
TEST(VtkReader, DeepNestingIsAnError) {
  std::string deep = "<VTKFile>";
  for (int k = 0; k < 100000; ++k) deep += "<a>";
  for (int k = 0; k < 100000; ++k) deep += "</a>";
  deep += "</VTKFile>";
  EXPECT_NE(vtk_error(deep).find("elements nested deeper than 256"), std::string::npos);
  std::string ok = "<VTKFile>";
  for (int k = 0; k < 200; ++k) ok += "<a>";
  for (int k = 0; k < 200; ++k) ok += "</a>";
  EXPECT_EQ(vtk_error(ok + "</VTKFile>"), "(no error)");
}

}  // namespace
