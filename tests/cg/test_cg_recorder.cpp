// solver/cg_recorder.hpp and the study pieces it writes through (cg/study/*): a static packing of
// known φ recorded in 2D and in a 3D periodic slab (every RVE must report it), the binary series
// read back, the probe files; and a dry 2D column collapse recorded end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lbdem/cg/snapshot.hpp"
#include "lbdem/cg/study/series_file.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/scenes/column_collapse.hpp"
#include "lbdem/solver/cg_recorder.hpp"

namespace {

namespace cg = lbdem::cg;
namespace dem = lbdem::dem;
namespace fs = std::filesystem;
namespace solver = lbdem::solver;
using lbdem::index_t;
constexpr double pi = std::numbers::pi;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lbdem_cg_recorder_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::stringstream ss;
  ss << std::ifstream(p).rdbuf();
  return ss.str();
}

// Square (2D) / cubic (3D) lattice of spacing a = ℓ/3 at (i + ½) a, radius 0.4 a, filling the
// tank [0, 10 ℓ] up to 5 ℓ. Every node RVE (2ℓ = 6a, corners on multiples of a) holds whole
// grains only: φ = π 0.4² (disks) or 4/3 π 0.4³ (spheres), exactly.
template <int D>
auto lattice_system(double a, int nx, int nz, int ny) {
  using V = lbdem::Vec<double, D>;
  dem::Domain<double, D> d;
  d.lo = V::Zero();
  d.hi = V::Zero();
  d.hi[0] = nx * a, d.hi[D - 1] = 2 * nz * a;
  if constexpr (D == 3) d.hi[1] = ny * a, d.periodic[1] = true;
  dem::System<dem::Model<double, D, dem::PaperLaw>> s(d);
  auto m = dem::Material<double>{};
  m.stiffness = 1e5, m.density = 2500;
  const int id = s.add_material(m);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < (D == 3 ? ny : 1); ++j)
      for (int i = 0; i < nx; ++i) {
        V x = V::Zero();
        x[0] = (i + 0.5) * a, x[D - 1] = (k + 0.5) * a;
        if constexpr (D == 3) x[1] = (j + 0.5) * a;
        s.add_particle(x, V::Zero(), 0.4 * a, id);
      }
  s.initialize();
  return s;
}

template <int D>
void static_lattice(int block, const std::string& name) {
  const double l = 0.009, a = l / 3;
  auto s = lattice_system<D>(a, 30, 15, 4);  // 10 ℓ long, 5 ℓ high, 4 a wide
  cg::study::CollapseScene scene;
  scene.column_length = 0.036, scene.column_height = 0.036, scene.tank_length = 0.09;
  scene.width = 4 * a;
  const auto dir = scratch(name);
  solver::CgRecorderOptions o;
  o.out = dir;
  o.grid.block = block;
  o.rheology.eta_f = 1e-3;
  o.probes = {"A:0.5,0.5", "B:2.4,0.01"};
  const double phi0 = D == 2 ? pi * 0.16 : 4.0 / 3.0 * pi * 0.064;
  std::vector<double> sampled;
  {
    solver::CgRecorder<double, D> rec(scene, o);
    EXPECT_EQ(rec.grid().nx(), 10 - block + 1);
    EXPECT_EQ(rec.grid().nz(), 5 - block + 1);
    for (int k = 0; k <= 20; ++k) {  // steps of 3 ms: frames at the first step past k Δt_CG
      const double t = 0.003 * k;
      if (rec.record(t, s)) sampled.push_back(t);
    }
    const auto& t = rec.last();
    for (index_t c = 0; c < t.n; ++c) {
      EXPECT_NEAR(t("phi", c), phi0, 1e-12) << name << " node " << c;
      EXPECT_FALSE(t.defined("mu", c)) << "no contacts: P = 0, mu undefined";
      EXPECT_TRUE(t.defined("vx", c));
    }
    rec.finish();
  }
  const std::vector<double> expect{0, 0.012, 0.021, 0.030, 0.042, 0.051, 0.060};
  ASSERT_EQ(sampled.size(), expect.size()) << name;
  for (std::size_t k = 0; k < expect.size(); ++k) EXPECT_NEAR(sampled[k], expect[k], 1e-12);
  for (const char* f : {"recorder.json", "fields.cgs", "fields.pvd", "fields_00006.vti",
                        "probe_A.csv", "probe_B.csv", "stages.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << name << " " << f;
  // The binary series: header, frame times and values (float32) as recorded.
  cg::study::SeriesReader in(dir / "fields.cgs");
  EXPECT_EQ(in.frames(), 7);
  EXPECT_EQ(in.header().dim, D);
  EXPECT_EQ(in.header().block, block);
  const auto g = in.header().grid<D>();
  EXPECT_EQ(g.n[0], 10 - block + 1);
  EXPECT_NEAR(g.lo[0], 0.5 * (block - 1) * l, 1e-15);
  EXPECT_NEAR(g.h[0], l, 1e-15);
  cg::FieldTable t;
  EXPECT_DOUBLE_EQ(in.read(3, t), 0.030);
  for (index_t c = 0; c < t.n; ++c) EXPECT_NEAR(t("phi", c), phi0, 1e-7);
  EXPECT_FALSE(t.defined("mu", 0));
  // Probe B lies below the first node and beyond the column: it reads the nearest node.
  const auto run = cg::study::StudyRun::from_json(lbdem::io::read_json(dir / "recorder.json"));
  EXPECT_EQ(run.frames, 7);
  ASSERT_EQ(run.probes.size(), 2u);
  EXPECT_EQ(run.probes[1].name, "B");
  const std::string csv = slurp(dir / "probe_A.csv");
  EXPECT_EQ(csv.rfind("t,stage,state,flags,phi,mu,eta,Theta,tau,P,gamma_dot,speed,I,J,St,G,Zc,"
                      "defined_phi,defined_mu",
                      0),
            0u)
      << csv.substr(0, 200);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  // No contacts, so G is undefined everywhere: stage 3 (no flow), state -1.
  EXPECT_NE(csv.find("\n0,3,-1,"), std::string::npos) << csv.substr(0, 400);
}

TEST(CgRecorder, StaticLatticeGivesItsKnownPhiInEveryRve2D) { static_lattice<2>(2, "lat2"); }
TEST(CgRecorder, StaticLatticeGivesItsKnownPhiInEveryRve3DSlab) { static_lattice<3>(2, "lat3"); }
TEST(CgRecorder, SingleCubeRvesGiveTheSamePhi) { static_lattice<2>(1, "lat2b1"); }

// A recorder saved to a checkpoint mid-series, the run killed after writing more frames, and a
// fresh recorder loaded in the same folder writes the same files as one recorder throughout:
// the series file (the killed run's later frames dropped), the .pvd, the probes, the stages.
TEST(CgRecorder, ContinuesASavedSeriesAfterARestart) {
  const double l = 0.009, a = l / 3;
  auto s = lattice_system<2>(a, 30, 15, 1);
  cg::study::CollapseScene scene;
  scene.column_length = 0.036, scene.column_height = 0.036, scene.tank_length = 0.09;
  const auto options = [&](const fs::path& dir) {
    solver::CgRecorderOptions o;
    o.out = dir;
    o.vti_every = 2;
    o.probes = {"A:0.5,0.5"};
    return o;
  };
  const auto whole = scratch("whole"), parts = scratch("parts");
  const auto time = [](int k) { return 0.003 * k; };
  {
    solver::CgRecorder<double, 2> rec(scene, options(whole));
    for (int k = 0; k <= 20; ++k) rec.record(time(k), s);
  }
  const fs::path ckp = parts / "state.ckp";
  {
    solver::CgRecorder<double, 2> rec(scene, options(parts));
    for (int k = 0; k <= 10; ++k) rec.record(time(k), s);
    lbdem::io::CheckpointWriter w(ckp, "cg-test", 1);
    rec.save(w, "cg");
    w.commit();
    // a frame more, then killed (here the destructor's finish() writes files the restarted
    // recorder's finish() replaces; a killed run writes none)
    for (int k = 11; k <= 14; ++k) rec.record(time(k), s);
  }
  {
    solver::CgRecorder<double, 2> rec(scene, options(parts));
    rec.load(lbdem::io::CheckpointReader(ckp, "cg-test"), "cg");
    for (int k = 11; k <= 20; ++k) rec.record(time(k), s);
    EXPECT_EQ(rec.frames(), 7);
  }
  for (const char* f : {"fields.cgs", "fields.pvd", "probe_A.csv", "stages.csv", "recorder.json"})
    EXPECT_EQ(slurp(whole / f), slurp(parts / f)) << f;
}

// A snapshot series continued after a restart: the same index as one series throughout.
TEST(SnapshotSeries, ResumesAfterTheSnapshotsOnDisk) {
  const auto whole = scratch("snaps_whole"), parts = scratch("snaps_parts");
  cg::Snapshot<2> snap;
  const std::vector<double> times = {0.0, 0.1, 1.0 / 3.0};
  {
    cg::SnapshotSeries w(whole);
    for (const double t : times) snap.t = t, w.write(snap);
  }
  {
    cg::SnapshotSeries w(parts);
    snap.t = times[0], w.write(snap);
    snap.t = times[1], w.write(snap);
  }
  cg::SnapshotSeries w(parts);
  w.resume({times[0], times[1]});
  snap.t = times[2], w.write(snap);
  EXPECT_EQ(w.size(), 3U);
  EXPECT_EQ(slurp(whole / "series.csv"), slurp(parts / "series.csv"));
  EXPECT_TRUE(fs::exists(parts / "particles_0002.csv"));
  EXPECT_THROW(w.resume({0.0}), lbdem::InputError);
}

// A dry 2D column collapse (dem/column_collapse.hpp: L_i = 12 d, A = 1, d = 3 mm), recorded from
// the gate's opening for 0.4 s, then analysed by `lbdem-cg study`. ℓ = 1.5 d here (the paper's
// 3 d would leave 4 cubes across this small column; its L_i is 10 ℓ). Checks: the frames, φ of
// the initial column against the packing's own solid fraction over the same interior, the probes'
// roles (C5 inside the column near the gate flows, C6 beyond the gate is empty until the front
// arrives) and the study's outputs.
TEST(CgRecorder, DryColumnCollapseRecordedAndStudied) {
  dem::ColumnCollapse<double> c;
  c.column_length = 0.036, c.aspect_ratio = 1.0, c.tank_length = 0.12;
  dem::System<dem::Model<double, 2, dem::PaperLaw>> s(dem::collapse_domain<double, 2>(c));
  s.settings.warn_small_step = false;
  const auto walls = dem::build_column(s, c);
  using V = lbdem::Vec<double, 2>;
  const double phi_pack =
      dem::solid_fraction(s, V(c.diameter, c.diameter),
                          V(c.column_length - c.diameter, c.column_height() - 2 * c.diameter));
  const auto dir = scratch("collapse");
  solver::CgRecorderOptions o;
  o.out = dir;
  o.vti_every = 10;
  o.grid.cell = 1.5 * c.diameter;
  solver::CgRecorder<double, 2> rec(solver::collapse_scene(c, s.domain()), o);
  dem::open_gate(s, walls, c);
  const double dt = s.step_limits().contact_time / c.steps_per_contact, t0 = s.time();
  while (s.time() - t0 <= 0.4 + 0.5 * dt) {
    rec.record(s.time() - t0, s);
    s.step(dt);
  }
  rec.finish();
  EXPECT_EQ(rec.frames(), 41);
  // φ at t = 0 over the RVEs inside the region where dem measured the packing's solid fraction
  // ([d, L_i - d] x [d, H_i - 2 d]): the same within 0.02 (different samples of one packing).
  cg::study::SeriesReader in(dir / "fields.cgs");
  ASSERT_EQ(in.frames(), 41);
  cg::FieldTable t;
  in.read(0, t);
  double sum = 0;
  int m = 0;
  const auto& g = rec.grid();
  for (index_t k = 0; k < t.n; ++k) {
    const double hx = 0.5 * g.rve(0), hz = 0.5 * g.rve(1);
    if (g.x(k) - hx >= c.diameter && g.x(k) + hx <= c.column_length - c.diameter &&
        g.z(k) - hz >= c.diameter && g.z(k) + hz <= c.column_height() - 2 * c.diameter)
      sum += t("phi", k), ++m;
  }
  ASSERT_GT(m, 2);
  std::printf("  dry collapse: %lld grains, phi packing %.4f, RVEs inside the column %.4f (%d)\n",
              static_cast<long long>(s.particles.size()), phi_pack, sum / m, m);
  EXPECT_NEAR(sum / m, phi_pack, 0.02);
  const auto& probes = rec.probes();
  const auto probe = [&](const char* name) -> const cg::study::ProbeSeries& {
    for (const auto& p : probes)
      if (p.probe.name == name) return p;
    throw std::runtime_error(name);
  };
  const auto spans = [&](const cg::study::ProbeSeries& p) {
    return cg::study::stages(p.G(), p.G_defined(), rec.run().stages);
  };
  EXPECT_TRUE(probe("C6").flags[0] & cg::empty) << "C6 (beyond the gate) is empty at first";
  EXPECT_FALSE(probe("C6").flags.back() & cg::empty) << "and reached by the flow";
  EXPECT_TRUE(spans(probe("C5")).flowed()) << "C5 at the gate flows";
  const auto c1 = spans(probe("C1"));
  std::printf("  C1 stages %lld .. %lld, C5 %lld .. %lld, C6 %lld .. %lld\n",
              static_cast<long long>(c1.first), static_cast<long long>(c1.last),
              static_cast<long long>(spans(probe("C5")).first),
              static_cast<long long>(spans(probe("C5")).last),
              static_cast<long long>(spans(probe("C6")).first),
              static_cast<long long>(spans(probe("C6")).last));
#ifdef LBDEM_CG_TOOL
  const std::string cmd = std::string(LBDEM_CG_TOOL) + " study " + dir.string() + " > " +
                          (dir / "study.log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 0) << slurp(dir / "study.log");
  for (const char* f : {"study.json", "fits.csv", "mean.csv", "mean_fast_flow.csv", "stages.csv",
                        "probe_C1.csv", "probe_C7.csv"})
    EXPECT_TRUE(fs::exists(dir / "study" / f)) << f;
  const auto j = lbdem::io::read_json(dir / "study" / "study.json");
  const auto& r = j["results"];
  EXPECT_EQ(r["frames"].as_int(), 41);
  EXPECT_GT(r["rves_that_flowed"].as_int(), 3);
  EXPECT_DOUBLE_EQ(r["G_0_estimate"]["paper"].as_double(), 0.002);
  EXPECT_TRUE(r["G_Y_estimate"].contains("phi_initial"));
  std::printf("  study: %s\n", slurp(dir / "study.log").c_str());
  // The recorder's probe file and the study's agree: same times and stages (the values differ by
  // the float32 rounding of the series, the states by the G_Y the study estimates).
  const auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    for (std::string l; std::getline(ss, l);) {
      std::size_t cut = 0;
      for (int k = 0; k < 2; ++k) cut = l.find(',', cut) + 1;
      out.push_back(l.substr(0, cut));
    }
    return out;
  };
  const auto a = lines(slurp(dir / "probe_C5.csv")),
             b = lines(slurp(dir / "study" / "probe_C5.csv"));
  EXPECT_EQ(a.size(), 42u);
  EXPECT_EQ(a, b);
  // Bad input: no recorder.json.
  const int bad = std::system((std::string(LBDEM_CG_TOOL) + " study " + (dir / "nope").string() +
                               " > " + (dir / "bad.log").string() + " 2>&1")
                                  .c_str());
  EXPECT_EQ(WIFEXITED(bad) ? WEXITSTATUS(bad) : -1, 2);
  EXPECT_NE(slurp(dir / "bad.log").find("recorder.json does not exist"), std::string::npos);
#endif
}

TEST(CgRecorder, BadOptionsAreRefusedClearly) {
  cg::study::CollapseScene scene;
  scene.column_length = 0.036, scene.column_height = 0.036, scene.tank_length = 0.09;
  const auto error = [&](auto&& edit) {
    solver::CgRecorderOptions o;
    o.out = scratch("bad");
    edit(o);
    try {
      solver::CgRecorder<double, 2> rec(scene, o);
    } catch (const lbdem::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const auto has = [](const std::string& s, const char* what) {
    return s.find(what) != std::string::npos;
  };
  EXPECT_TRUE(has(error([](auto& o) { o.probes = {"C9:0.5"}; }), "must be NAME:x,z"));
  EXPECT_TRUE(has(error([](auto& o) { o.probes = {"C9:3.0,0.5"}; }),
                  "probe C9 at x = 0.108, z = 0.018 lies outside the RVE grid [0, 0.09]"));
  EXPECT_TRUE(has(error([](auto& o) { o.interval = 0; }), "interval 0 must be finite and > 0"));
  EXPECT_TRUE(has(error([](auto& o) { o.grid.block = 0; }), "RVE block 0 must be in 1 .. 8"));
  EXPECT_TRUE(has(error([](auto& o) { o.stage_window = 4; }), "window 4 must be odd"));
}

}  // namespace
