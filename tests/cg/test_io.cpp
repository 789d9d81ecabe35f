// Snapshot format reader/writer (cg/snapshot.hpp), field output (cg/output.hpp) and the
// lbdem-cg tool run end to end on a generated snapshot series.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cg_test_util.hpp"
#include "lbdem/cg.hpp"
#include "lbdem/cg/output.hpp"
#include "lbdem/cg/snapshot.hpp"

namespace {

using namespace lbdem::cg;
namespace fs = std::filesystem;
using lbdem::index_t;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lbdem_cg_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string error_of(const std::string& particles, const std::string& contacts) {
  try {
    (void)read_snapshot<3>(particles, contacts);
  } catch (const lbdem::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

/// The static column as a snapshot (SoA copy), sheared with v_x = γ̇ z.
Snapshot<3> column_snapshot(double t, double shear) {
  const cgtest::Column col;
  Snapshot<3> s;
  s.t = t;
  s.has_branches = true;
  for (int a = 0; a < 3; ++a) {
    s.x[a] = col.p.x[static_cast<std::size_t>(a)];
    s.v[a].assign(s.x[a].size(), 0.0);
    s.cp[a] = col.c.c[static_cast<std::size_t>(a)];
    s.f[a] = col.c.f[static_cast<std::size_t>(a)];
    s.bi[a] = col.c.bi[static_cast<std::size_t>(a)];
    s.bj[a] = col.c.bj[static_cast<std::size_t>(a)];
  }
  for (std::size_t k = 0; k < s.x[2].size(); ++k) s.v[0][k] = shear * s.x[2][k];
  s.r = col.p.r;
  s.m = col.p.m;
  s.ci = col.c.i;
  s.cj = col.c.j;
  return s;
}

TEST(Snapshot, WriteThenReadGivesTheSameFields) {
  const auto d = scratch("roundtrip");
  const auto s = column_snapshot(0.0, 0.3);
  write_snapshot(s, (d / "p.csv").string(), (d / "c.csv").string());
  const auto r = read_snapshot<3>((d / "p.csv").string(), (d / "c.csv").string());
  ASSERT_EQ(r.particles(), s.particles());
  ASSERT_EQ(r.contacts(), s.contacts());
  EXPECT_TRUE(r.has_branches);
  // Same CG result from the original and the file.
  CoarseGrain<double, 3, Z, Box> cg({0, 0, 0}, {3, 3, 12}, 1.0);
  cg.set_periodic(0b011);
  const auto a = cg.compute(s.particle_view(), s.contact_view());
  const auto b = cg.compute(r.particle_view(), r.contact_view());
  for (std::size_t q = 0; q < a.data.size(); ++q) EXPECT_DOUBLE_EQ(a.data[q], b.data[q]);
}

TEST(Snapshot, IdsDensityColumnsCommentsAnd2D) {
  const auto d = scratch("ids");
  write_file(d / "p.csv", "# two disks\nid,x,y,vx,vy,r,rho\n10,0,0,1,0,0.5,2\n20,1,0,0,0,0.5,2\n");
  write_file(d / "c.csv", "i,j,cx,cy,fx,fy\n10,20,0.5,0,-1,0\n20,-1,1.5,0,-2,0\n");
  const auto s = read_snapshot<2>((d / "p.csv").string(), (d / "c.csv").string());
  ASSERT_EQ(s.particles(), 2);
  EXPECT_NEAR(s.m[0], 2 * std::numbers::pi * 0.25, 1e-15);  // m = ρ π r²
  EXPECT_EQ(s.ci[0], 0);
  EXPECT_EQ(s.cj[0], 1);
  EXPECT_EQ(s.ci[1], 1);
  EXPECT_EQ(s.cj[1], -1);
}

TEST(Snapshot, BadFilesGiveClearErrors) {
  const auto d = scratch("bad");
  const auto p = (d / "p.csv").string(), c = (d / "c.csv").string();
  const auto has = [](const std::string& s, const std::string& what) {
    return s.find(what) != std::string::npos;
  };
  EXPECT_TRUE(has(error_of((d / "nope.csv").string(), ""), "cannot open"));
  write_file(p, "x,y,z,vx,vy,vz,m\n0,0,0,0,0,0,1\n");
  EXPECT_TRUE(has(error_of(p, ""), "missing column 'r'"));
  write_file(p, "x,y,z,vx,vy,vz,r,m\n0,0,0,0,0,0,0.5,1\n0,abc,0,0,0,0,0.5,1\n");
  EXPECT_TRUE(has(error_of(p, ""), "line 3, column 'y': 'abc' is not a number"));
  write_file(p, "x,y,z,vx,vy,vz,r,m\n0,0,0,0,0,0,-0.5,1\n");
  EXPECT_TRUE(has(error_of(p, ""), "radius -0.5 must be > 0"));
  write_file(p, "x,y,vx,vy,r,m\n0,0,0,0,0.5,1\n");
  EXPECT_TRUE(has(error_of(p, ""), "missing column 'z' (a 3D snapshot; use --dim 2 for disks)"));
  write_file(p, "x,y,z,vx,vy,vz,r,m\n0,0,0,0,0,0,0.5,1\n");
  write_file(c, "i,j,cx,cy,cz,fx,fy,fz\n0,3,0,0,0,1,0,0\n");
  EXPECT_TRUE(has(error_of(p, c), "j = 3 but there are 1 particles"));
  write_file(c, "i,j,cx,cy,cz,fx,fy,fz\n0,-1,0,0\n");
  EXPECT_TRUE(has(error_of(p, c), "line 2 has 4 fields, the header has 8"));
  write_file(d / "s.csv", "t,particles\n1,p.csv\n0.5,p.csv\n");
  try {
    (void)read_series((d / "s.csv").string());
    FAIL();
  } catch (const lbdem::InputError& e) {
    EXPECT_TRUE(has(e.what(), "line 3: time 0.5 does not increase")) << e.what();
  }
}

// Contact files may give the contact point, the branch vectors, or both; each set complete.
TEST(Snapshot, BranchesWithoutContactPointsAndIncompleteColumnSetsAreRefused) {
  const auto d = scratch("columns");
  const auto s = column_snapshot(0.0, 0.3);
  write_snapshot(s, (d / "p.csv").string(), (d / "c.csv").string());
  auto nop = s;
  nop.has_points = false;  // branches only: the point is x_i - b_i
  write_snapshot(nop, (d / "p.csv").string(), (d / "c_nop.csv").string());
  const auto r = read_snapshot<3>((d / "p.csv").string(), (d / "c_nop.csv").string());
  EXPECT_FALSE(r.has_points);
  EXPECT_TRUE(r.has_branches);
  CoarseGrain<double, 3, Z, Box, RheologyFields> cg({0, 0, 0}, {3, 3, 12}, 1.0);
  cg.set_periodic(0b011);
  const auto a = cg.compute(s.particle_view(), s.contact_view());
  const auto b = cg.compute(r.particle_view(), r.contact_view());
  const cgtest::Column col;
  for (index_t k = 0; k < a.n; ++k) {
    EXPECT_NEAR(b("P", k), a("P", k), 1e-12 * a("P", 0)) << k;
    EXPECT_NEAR(b("P", k), col.weight_above(k + 0.5), 1e-9 * a("P", 0)) << k;
  }
  const auto p = (d / "p.csv").string(), c = (d / "c.csv").string();
  const auto has = [](const std::string& e, const std::string& what) {
    return e.find(what) != std::string::npos;
  };
  write_file(c, "i,j,cx,cy,cz,fx,fy,fz,bjx,bjy,bjz\n0,1,0,0,0,1,0,0,0,0,0\n");
  EXPECT_TRUE(has(error_of(p, c), "has branch vectors bjx.. but not bix..; give both"))
      << error_of(p, c);
  write_file(c, "i,j,cx,cy,fx,fy,fz\n0,1,0,0,1,0,0\n");
  EXPECT_TRUE(has(error_of(p, c), "has column(s) cx, cy but not cz; give all of cx..cz or none"))
      << error_of(p, c);
  write_file(c, "i,j,fx,fy,fz,bix,bjx,bjy,bjz\n0,1,1,0,0,0,0,0,0\n");
  EXPECT_TRUE(has(error_of(p, c), "has column(s) bix but not biy, biz")) << error_of(p, c);
  write_file(c, "i,j,fx,fy,fz\n0,1,1,0,0\n");
  EXPECT_TRUE(has(error_of(p, c), "needs the contact point (cx, cy, cz) or the branch vectors"))
      << error_of(p, c);
  // The view itself: branch_j without branch_i, or neither points nor branches.
  auto v = s.contact_view();
  v.branch_i = {};
  try {
    (void)cg.compute(s.particle_view(), v);
    ADD_FAILURE() << "branch_j without branch_i accepted";
  } catch (const lbdem::InputError& e) {
    EXPECT_TRUE(has(e.what(), "branch_i is missing but branch_j is set")) << e.what();
  }
  v = s.contact_view();
  v.point = {}, v.branch_i = {}, v.branch_j = {};
  try {
    (void)cg.compute(s.particle_view(), v);
    ADD_FAILURE() << "contacts without points or branches accepted";
  } catch (const lbdem::InputError& e) {
    EXPECT_TRUE(has(e.what(), "neither contact points nor branch vectors")) << e.what();
  }
}

// Found by tests/fuzz/fuzz_snapshot (UBSan: 1e+300 is outside the range of long long): an id is
// converted to an integer, which is undefined for a value beyond long long's range.
TEST(Snapshot, IdsBeyondTheIntegerRangeAreErrors) {
  const auto d = scratch("ids");
  const auto p = (d / "p.csv").string(), c = (d / "c.csv").string();
  const auto has = [](const std::string& s, const std::string& what) {
    return s.find(what) != std::string::npos;
  };
  for (const char* id : {"1e300", "-1e300", "nan", "inf", "2.5"}) {
    write_file(p, std::string("id,x,y,z,vx,vy,vz,r,m\n") + id + ",0,0,0,0,0,0,0.5,1\n");
    EXPECT_TRUE(has(error_of(p, ""), "line 2: id ")) << id << ": " << error_of(p, "");
    EXPECT_TRUE(has(error_of(p, ""), "is not an integer of at most 2^53")) << id;
  }
  write_file(p, "id,x,y,z,vx,vy,vz,r,m\n3,0,0,0,0,0,0,0.5,1\n");
  write_file(c, "i,j,cx,cy,cz,fx,fy,fz\n3,1e300,0,0,0,1,0,0\n");
  EXPECT_TRUE(has(error_of(p, c), "c.csv line 2: id 1e+300 is not an integer of at most 2^53"))
      << error_of(p, c);
  write_file(c, "i,j,cx,cy,cz,fx,fy,fz\n3,-1,0,0,0,1,0,0\n");
  EXPECT_EQ(error_of(p, c), "(no error)");  // j = -1 (a wall) stays valid
}

TEST(Output, CsvHasAHeaderAndOneRowPerRveAndVtiIsImageData) {
  const auto d = scratch("out");
  const auto s = column_snapshot(0.0, 0.0);
  CoarseGrain<double, 3, Z, Box, RheologyFields> cg({0, 0, 0}, {3, 3, 12}, 2.0);
  cg.set_periodic(0b011);
  const auto t = cg.compute(s.particle_view(), s.contact_view());
  {
    FieldCsv<3> csv((d / "f.csv").string(), cg.grid());
    csv.write(0.0, t);
    csv.write(1.0, t);
  }
  std::ifstream in(d / "f.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,ix,iy,iz,x,y,z,flags,phi,rho,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 2 * 6);
  write_vti((d / "f.vti").string(), cg.grid(), t);
  std::stringstream vti;
  vti << std::ifstream(d / "f.vti").rdbuf();
  EXPECT_NE(vti.str().find("WholeExtent=\"0 0 0 0 0 6\""), std::string::npos)
      << vti.str().substr(0, 400);
  EXPECT_NE(vti.str().find("Name=\"mu\""), std::string::npos);
  EXPECT_EQ(vti.str().find("nan"), std::string::npos);
}

#ifdef LBDEM_CG_TOOL
std::string slurp(const fs::path& p) {
  std::stringstream ss;
  ss << std::ifstream(p).rdbuf();
  return ss.str();
}

int tool(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(LBDEM_CG_TOOL) + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Tool, RunsASeriesAndWritesFieldsAveragesAndFits) {
  const auto d = scratch("tool");
  std::ofstream idx(d / "index.csv");
  idx << "t,particles,contacts\n";
  for (int k = 0; k < 4; ++k) {
    const auto s = column_snapshot(0.1 * k, 2.0 * (k + 1));
    const std::string p = "p" + std::to_string(k) + ".csv", c = "c" + std::to_string(k) + ".csv";
    write_snapshot(s, (d / p).string(), (d / c).string());
    idx << 0.1 * k << ',' << p << ',' << c << '\n';
  }
  idx.close();
  const auto out = d / "out";
  ASSERT_EQ(tool("--series " + (d / "index.csv").string() + " --coords z --cell 1 --periodic xy" +
                     " --lo 0,0,0 --hi 3,3,12 --eta-f 1e-3 --GY 1e-5 --out " + out.string(),
                 d / "log.txt"),
            0)
      << slurp(d / "log.txt");
  for (const char* f : {"fields.csv", "mean.csv", "stderr.csv", "fits.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // mean.csv: pressure = weight above the slab centre (the column's static stresses).
  std::ifstream in(out / "mean.csv");
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const cgtest::Column c;
  int k = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) v.push_back(std::stod(x));
    const double w = c.weight_above(k + 0.5);
    EXPECT_NEAR(v[col("P")], w, 1e-9 * w) << k;
    ++k;
  }
  EXPECT_EQ(k, 12);
  EXPECT_NE(slurp(out / "fits.csv").find("G_Y,1e-05"), std::string::npos);
  // An ensemble of two copies of the run: the ensemble mean is the run's mean, its standard
  // error 0; without --lo/--hi the grids could differ, which is refused.
  const auto ens = d / "ens";
  const std::string idx2 = (d / "index.csv").string() + "," + (d / "index.csv").string();
  ASSERT_EQ(tool("--ensemble " + idx2 + " --coords z --cell 1 --periodic xy --lo 0,0,0 " +
                     "--hi 3,3,12 --eta-f 1e-3 --GY 1e-5 --out " + ens.string(),
                 d / "log2.txt"),
            0)
      << slurp(d / "log2.txt");
  EXPECT_EQ(slurp(ens / "ensemble_mean.csv"), slurp(out / "mean.csv"));
  EXPECT_TRUE(fs::exists(ens / "run_1" / "fits.csv"));
  EXPECT_EQ(tool("--ensemble " + idx2 + " --coords z", d / "log3.txt"), 2);
  EXPECT_NE(slurp(d / "log3.txt").find("--ensemble needs --lo and --hi"), std::string::npos);
}

TEST(Tool, HelpAndBadInputGiveClearMessages) {
  const auto d = scratch("toolerr");
  EXPECT_EQ(tool("--help", d / "h.txt"), 0);
  EXPECT_NE(slurp(d / "h.txt").find("--series"), std::string::npos);
  EXPECT_EQ(tool("--bogus 1", d / "e1.txt"), 2);
  EXPECT_NE(slurp(d / "e1.txt").find("unknown option '--bogus'"), std::string::npos);
  EXPECT_EQ(tool("--particles " + (d / "none.csv").string(), d / "e2.txt"), 2);
  EXPECT_NE(slurp(d / "e2.txt").find("cannot open"), std::string::npos);
  EXPECT_EQ(tool("--particles x.csv --cell abc", d / "e3.txt"), 2);
  EXPECT_NE(slurp(d / "e3.txt").find("option '--cell': invalid value 'abc': expected a number"),
            std::string::npos);
  EXPECT_EQ(tool("--particles x.csv --dim 4", d / "e4.txt"), 2);
  EXPECT_NE(slurp(d / "e4.txt").find("--dim 4 must be 2 or 3"), std::string::npos);
  // A periodic domain must be given: the bounding box of the particles is not the cell.
  const auto s = column_snapshot(0.0, 0.0);
  write_snapshot(s, (d / "p.csv").string(), (d / "c.csv").string());
  const std::string one =
      "--particles " + (d / "p.csv").string() + " --contacts " + (d / "c.csv").string();
  EXPECT_EQ(tool(one + " --coords z --periodic xy --out " + (d / "o").string(), d / "e5.txt"), 2);
  EXPECT_NE(slurp(d / "e5.txt").find("--periodic xy needs --lo and --hi"), std::string::npos)
      << slurp(d / "e5.txt");
  EXPECT_EQ(tool(one + " --coords z --periodic xy --lo 0,0,0 --hi 3,3,12 --lees-edwards zq,0,1",
                 d / "e6.txt"),
            2);
  EXPECT_NE(slurp(d / "e6.txt").find("--lees-edwards 'zq,0,1': axis 'q'"), std::string::npos)
      << slurp(d / "e6.txt");
  EXPECT_EQ(tool(one + " --coords z --periodic xy --lo 0,0,0 --hi 3,3,12 --lees-edwards zx,0,1",
                 d / "e7.txt"),
            2);
  EXPECT_NE(slurp(d / "e7.txt").find("gradient axis z and its flow axis x periodic"),
            std::string::npos)
      << slurp(d / "e7.txt");
}
#endif

}  // namespace
