// solver/output.hpp and io/series.hpp: every array write_particles and write_fluid produce, read
// back with io::read_vtk and compared value for value with the solver's state, in 2D (partially
// saturated coupling, an obstacle, the DEM box off the origin) and 3D (bounce-back), in the
// default appended raw format and zlib-compressed; a fluid-only and a dry solver; the series'
// numbered files and .pvd.
#include "lbdem/solver/output.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "lbdem/io/series.hpp"
#include "lbdem/io/vtk_reader.hpp"
#include "output_scenes.hpp"

namespace {
using namespace lbdem;
using test::Expected;
using test::expected_fluid;
using test::OutScene2;
using test::OutScene3;

std::filesystem::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "lbdem_solver_output_tests" /
             (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  return dir;
}

/// prefix + k + ext (appended piecewise: g++ 12 warns falsely on "literal" + std::string).
std::string numbered(const char* prefix, int k, const char* ext) {
  std::string s(prefix);
  s += std::to_string(k);
  s += ext;
  return s;
}

std::vector<io::VtkOptions> formats() {
  std::vector<io::VtkOptions> f = {{}, {io::VtkFormat::binary}, {io::VtkFormat::ascii}};
  if (io::vtk_zlib_available)
    f.push_back({io::VtkFormat::appended, io::VtkHeaderType::uint64, io::VtkCompression::zlib});
  return f;
}

template <class P>
void expect_particles(const io::VtkFile& f, const P& p, const std::string& what) {
  constexpr int D = P::dim;
  const auto n = static_cast<std::size_t>(p.size());
  EXPECT_EQ(f.piece().attribute("NumberOfPoints"), std::to_string(n)) << what;
  const auto& pts = f.array("Points", "Points");
  const auto& v = f.array("PointData", "velocity");
  const auto& w = f.array("PointData", "omega");
  const auto& F = f.array("PointData", "force");
  const auto& H = f.array("PointData", "hydro_force");
  for (const auto* a : {&pts, &v, &w, &F, &H}) {
    ASSERT_EQ(a->components, 3) << what << " " << a->name;
    ASSERT_EQ(a->tuples(), n) << what << " " << a->name;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = 0; a < 3; ++a) {
      const bool in = a < std::size_t(D);
      EXPECT_EQ(pts.values[3 * i + a], in ? p.x[a][i] : 0.0) << what << " x " << i;
      EXPECT_EQ(v.values[3 * i + a], in ? p.v[a][i] : 0.0) << what << " v " << i;
      EXPECT_EQ(F.values[3 * i + a], in ? p.f[a][i] : 0.0) << what << " f " << i;
      EXPECT_EQ(H.values[3 * i + a], in ? p.f_ext[a][i] : 0.0) << what << " f_ext " << i;
      const double spin =
          D == 3 ? p.w[std::min<std::size_t>(a, p.w.size() - 1)][i] : (a == 2 ? p.w[0][i] : 0.0);
      EXPECT_EQ(w.values[3 * i + a], spin) << what << " omega " << i;
    }
    double s2 = 0;
    for (std::size_t a = 0; a < std::size_t(D); ++a) s2 += p.v[a][i] * p.v[a][i];
    // |v| to 2 ulps: the writer's loop may fuse its multiply-adds and this one not.
    EXPECT_NEAR(f.array("PointData", "speed").values[i], std::sqrt(s2), 4.5e-16 * std::sqrt(s2))
        << what;
    EXPECT_EQ(f.array("PointData", "radius").values[i], p.radius[i]) << what;
    EXPECT_EQ(f.array("PointData", "mass").values[i], p.mass[i]) << what;
    EXPECT_EQ(f.array("PointData", "material").values[i], p.material[i]) << what;
    EXPECT_EQ(f.array("PointData", "fixed").values[i], p.fixed(index_t(i)) ? 1.0 : 0.0) << what;
    EXPECT_EQ(f.array("PointData", "id").values[i], double(i)) << what;
  }
  EXPECT_EQ(f.array("PointData", "material").type, "Int32");
  EXPECT_EQ(f.array("PointData", "fixed").type, "UInt8");
  EXPECT_EQ(f.array("PointData", "id").type, "Int64");
  EXPECT_EQ(f.piece().child("PointData").attribute("Scalars"), "radius");
  EXPECT_EQ(f.piece().child("PointData").attribute("Vectors"), "velocity");
}

template <class Sol>
void expect_fluid(const io::VtkFile& f, const Sol& s, const std::string& what, bool single) {
  const Expected e = expected_fluid(s);
  const auto as_written = [single](double x) { return single ? double(float(x)) : x; };
  for (const char* name : {"pressure", "velocity", "density", "solid_fraction"})
    EXPECT_EQ(f.array("CellData", name).type, single ? "Float32" : "Float64") << what << name;
  const auto& p = f.array("CellData", "pressure").values;
  const auto& rho = f.array("CellData", "density").values;
  const auto& u = f.array("CellData", "velocity").values;
  const auto& sol = f.array("CellData", "solid_fraction").values;
  const auto& fl = f.array("CellData", "fluid").values;
  ASSERT_EQ(p.size(), e.p.size()) << what;
  ASSERT_EQ(u.size(), e.u.size()) << what;
  for (std::size_t k = 0; k < e.p.size(); ++k) {
    EXPECT_EQ(p[k], as_written(e.p[k])) << what << " cell " << k;
    EXPECT_EQ(rho[k], as_written(e.rho[k])) << what << " cell " << k;
    EXPECT_EQ(sol[k], as_written(e.solid[k])) << what << " cell " << k;
    EXPECT_EQ(fl[k], e.fluid[k]) << what << " cell " << k;
  }
  for (std::size_t k = 0; k < e.u.size(); ++k)
    EXPECT_EQ(u[k], as_written(e.u[k])) << what << " u " << k;
  EXPECT_EQ(f.array("CellData", "fluid").type, "UInt8");
  EXPECT_FALSE(f.piece().has_child("PointData"));
}

TEST(SolverOutput, Particles2DEveryArrayInEveryFormat) {
  OutScene2 sc;
  const auto& p = sc.s.dem().particles;
  ASSERT_TRUE(p.fixed(2));
  ASSERT_NE(p.f_ext[0][0], 0.0) << "the coupling has loaded the disks";
  const auto dir = scratch();
  int k = 0;
  for (const auto& opt : formats()) {
    const auto path = dir / numbered("p", k++, ".vtp");
    solver::write_particles(sc.s, path, opt);
    expect_particles(io::read_vtk(path), p, path.filename().string());
  }
  EXPECT_EQ(io::read_vtk(dir / "p0.vtp").array("PointData", "material").values,
            (std::vector<double>{0, 1, 0}));
}

TEST(SolverOutput, Fluid2DPhysicalUnitsSolidFractionAndObstacle) {
  OutScene2 sc;
  const auto dir = scratch();
  int k = 0;
  for (const auto& opt : formats()) {
    const auto path = dir / numbered("f", k++, ".vti");
    solver::write_fluid(sc.s, path, opt);
    const auto f = io::read_vtk(path);
    // Cells of Δx from the DEM box's lower corner (0.01, -0.02); a flat z axis.
    EXPECT_EQ(f.dataset().attribute("WholeExtent"), "0 20 0 16 0 0");
    EXPECT_EQ(f.dataset().attribute("Origin"), "0.01 -0.02 0");
    EXPECT_EQ(f.dataset().attribute("Spacing"), "1e-04 1e-04 1e-04");
    expect_fluid(f, sc.s, path.filename().string(), false);
  }
  const auto f = io::read_vtk(dir / "f0.vti");
  const auto& fl = f.array("CellData", "fluid").values;
  EXPECT_EQ(fl[16 + 20 * 10], 0.0) << "obstacle cell (16, 10)";
  EXPECT_EQ(fl[15 + 20 * 10], 1.0);
  double covered = 0, max_solid = 0;
  for (const double e : f.array("CellData", "solid_fraction").values) {
    covered += e;
    max_solid = std::max(max_solid, e);
  }
  EXPECT_GT(max_solid, 0.99) << "a cell inside a disk is fully covered";
  // Σ ε Δx² is the disks' area the coupling sees to a fraction of a cell per disk.
  const double area = M_PI * (3.5e-4 * 3.5e-4 + 3.1e-4 * 3.1e-4 + 2.5e-4 * 2.5e-4);
  EXPECT_NEAR(covered * 1e-8, area, 0.05 * area);
  // The fluid moves: the disks have stirred it.
  double umax = 0;
  for (const double u : f.array("CellData", "velocity").values) umax = std::max(umax, std::abs(u));
  EXPECT_GT(umax, 1e-5);
}

TEST(SolverOutput, Fluid2DSinglePrecision) {
  OutScene2 sc;
  const auto path = scratch() / "f.vti";
  solver::write_fluid<float>(sc.s, path);
  expect_fluid(io::read_vtk(path), sc.s, "float", true);
}

TEST(SolverOutput, BounceBack3DParticlesAndSolidNodes) {
  OutScene3 sc;
  const auto dir = scratch();
  int k = 0;
  for (const auto& opt : formats()) {
    const auto pp = dir / numbered("p", k, ".vtp");
    const auto fp = dir / numbered("f", k++, ".vti");
    solver::write_particles(sc.s, pp, opt);
    solver::write_fluid(sc.s, fp, opt);
    expect_particles(io::read_vtk(pp), sc.s.dem().particles, pp.filename().string());
    const auto f = io::read_vtk(fp);
    EXPECT_EQ(f.dataset().attribute("WholeExtent"), "0 12 0 12 0 8");
    EXPECT_EQ(f.dataset().attribute("Origin"), "0 0 0");
    expect_fluid(f, sc.s, fp.filename().string(), false);
  }
  const auto f = io::read_vtk(dir / "f0.vti");
  double solid = 0;
  for (const double e : f.array("CellData", "solid_fraction").values) solid += e;
  EXPECT_EQ(solid, double(sc.s.coupling().solid_count()));
  EXPECT_GT(solid, 0.0);
}

TEST(SolverOutput, FluidOnlyAndDryModels) {
  using Wet = solver::FluidModel<double, lattice::D2Q9, lbm::BGK<lattice::D2Q9, double>>;
  lbm::Domain<2> d;
  d.size = {6, 4, 1};
  solver::Solver<Wet> w(d, {1e-3, 1e-2, 998}, lbm::BGK<lattice::D2Q9, double>(0.9));
  w.fluid_acceleration = Vec<double, 2>(1e-3, 0);
  w.run(3);
  const auto dir = scratch();
  solver::write_fluid(w, dir / "wet.vti");
  const auto f = io::read_vtk(dir / "wet.vti");
  EXPECT_EQ(f.dataset().attribute("Origin"), "0 0 0");
  EXPECT_FALSE(f.has_array("CellData", "solid_fraction")) << "no coupling, no solid fraction";
  const double vs = 1e-3 / 1e-2;
  EXPECT_EQ(f.array("CellData", "velocity").values[3 * 7], w.fluid().velocity(1, 1)[0] * vs);
  EXPECT_EQ(f.array("CellData", "density").values[7], w.fluid().density(1, 1) * 998);
  // A bare lbm::Fluid with its units and an origin: the same cells, placed there.
  solver::write_fluid(w.fluid(), w.units(), dir / "bare.vti", {}, {0.5, -1.0, 0.0});
  const auto b = io::read_vtk(dir / "bare.vti");
  EXPECT_EQ(b.dataset().attribute("Origin"), "0.5 -1 0");
  for (const char* name : {"pressure", "velocity", "density", "fluid"})
    EXPECT_EQ(b.array("CellData", name).values, f.array("CellData", name).values) << name;
  EXPECT_FALSE(b.has_array("CellData", "solid_fraction"));
  try {
    solver::write_fluid(w.fluid(), {0, 1, 1}, dir / "bad.vti");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "lbdem: write_fluid: units dx = 0 m, dt = 1 s, rho = 1 kg/m^3 must be finite and "
                 "> 0");
  }

  using Dry = solver::DryModel<double, 3, dem::PaperLaw>;
  dem::Domain<double, 3> box;
  solver::Solver<Dry> s(box, 1e-4);
  const int m = s.dem().add_material(test::out_glass());
  s.dem().add_particle(Vec<double, 3>(0.5, 0.5, 0.5), Vec<double, 3>(1, 2, 3), 0.01, m);
  s.dem().particles.set_omega(0, dem::Ang<double, 3>(4, 5, 6));
  solver::write_particles(s, dir / "dry.vtp");
  expect_particles(io::read_vtk(dir / "dry.vtp"), s.dem().particles, "dry solver");
  solver::write_particles(s.dem(), dir / "system.vtp");  // a dem::System, as dry_collapse holds
  expect_particles(io::read_vtk(dir / "system.vtp"), s.dem().particles, "system");
  EXPECT_EQ(io::read_vtk(dir / "system.vtp").array("PointData", "omega").values,
            (std::vector<double>{4, 5, 6}));
  dem::Particles<double, 2> none;
  solver::write_particles(none, dir / "none.vtp");
  EXPECT_EQ(io::read_vtk(dir / "none.vtp").array("Points", "Points").values.size(), 0U);
}

// The paper's model (velocity-shift forcing, limiter, PaperPsm's one-particle-per-cell coverage)
// compiles and writes like the others: solid_fraction from its coupling, velocities from the
// fluid's own macro() (which adds the forcing's half step).
TEST(SolverOutput, PaperModelWritesItsSolidFraction) {
  using Paper = solver::PaperModel<double, lattice::D2Q9>;
  dem::Domain<double, 2> box;
  box.hi = Vec<double, 2>(16e-4, 16e-4);
  box.periodic = {true, true};
  lbm::Domain<2> fd;
  fd.size = {16, 16, 1};
  const double tau = 0.8, dx = 1e-4, dt = (tau - 0.5) / 3 * dx * dx / 1e-6;
  solver::Solver<Paper> s(box, fd, {dx, dt, 1000}, Paper::make_collision(tau, 0.0));
  const int m = s.dem().add_material(test::out_glass());
  s.dem().add_particle(Vec<double, 2>(8e-4, 8e-4), Vec<double, 2>::Zero(), 3.5e-4, m);
  s.fluid_acceleration = Vec<double, 2>(1e-3, 0);
  s.settings.min_cells_per_diameter = 4;  // small on purpose: no resolution warning
  s.run(3);
  const auto dir = scratch();
  solver::write_fluid(s, dir / "paper.vti");
  solver::write_particles(s, dir / "paper.vtp");
  const auto f = io::read_vtk(dir / "paper.vti");
  expect_fluid(f, s, "paper", false);
  expect_particles(io::read_vtk(dir / "paper.vtp"), s.dem().particles, "paper");
  double covered = 0;
  for (const double e : f.array("CellData", "solid_fraction").values) covered += e;
  EXPECT_GT(covered, 10.0) << "the disk covers about 38 cells";
}

TEST(Series, NumberedFilesAndTheirCollection) {
  const auto dir = scratch() / "out";
  io::Series series(dir, "fluid", ".vti");
  EXPECT_TRUE(std::filesystem::exists(dir / "fluid.pvd"));
  EXPECT_EQ(series.next_path(), dir / "fluid_0000.vti");
  OutScene2 sc;
  std::vector<double> times;
  for (int k = 0; k < 3; ++k) {
    times.push_back(sc.s.time());
    const auto p = series.write(
        sc.s.time(), [&](const std::filesystem::path& path) { solver::write_fluid(sc.s, path); });
    EXPECT_EQ(p, dir / numbered("fluid_000", k, ".vti"));
    sc.s.step();
  }
  EXPECT_EQ(series.size(), 3U);
  // A callback that throws moves neither the counter nor the .pvd.
  EXPECT_THROW(
      series.write(1.0, [](const std::filesystem::path&) { throw std::runtime_error("x"); }),
      std::runtime_error);
  EXPECT_EQ(series.size(), 3U);
  const auto pvd = io::read_vtk(dir / "fluid.pvd");
  const auto& c = pvd.root.child("Collection").children;
  ASSERT_EQ(c.size(), 3U);
  EXPECT_EQ(c[2].attribute("file"), "fluid_0002.vti");
  for (int k = 0; k < 3; ++k) EXPECT_EQ(std::stod(c[k].attribute("timestep")), times[k]);
  for (int k = 0; k < 3; ++k) EXPECT_NO_THROW((void)io::read_vtk(dir / c[k].attribute("file")));

  io::Series wide(dir, "p", ".vtp", 1);
  for (int k = 0; k < 11; ++k) wide.write(k, [](const std::filesystem::path&) {});
  EXPECT_EQ(wide.next_path(), dir / "p_11.vtp");
  auto error = [](auto&& make) {
    try {
      make();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error([&] { io::Series(dir, "a/b", ".vti"); }),
            "lbdem: series name 'a/b' must be non-empty and hold no path separator");
  EXPECT_EQ(error([&] { io::Series(dir, "a", "vti"); }),
            "lbdem: series 'a': extension 'vti' must start with '.', e.g. \".vti\"");
  EXPECT_EQ(error([&] { io::Series(dir, "a", ".vti", 0); }),
            "lbdem: series 'a': 0 digits, allowed range [1, 18]");
  EXPECT_EQ(error([&] { wide.write(std::nan(""), [](const std::filesystem::path&) {}); }),
            "lbdem: series 'p': time must be finite, got nan");
}

}  // namespace
