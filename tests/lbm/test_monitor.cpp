// The run-time stability monitor: non-finite fields, non-positive density and lattice speeds
// above the limit stop a run with a StabilityError naming the step, the cell and the cause; the
// last good state can be kept; a speed above 0.1 warns once. The extreme case is lbmpy's
// lid-driven cavity benchmark setting (40^2, u_lid = 0.05, tau = 0.500025, 1000 steps), which
// BGK cannot run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "cavity.hpp"
#include "lbdem/lbm.hpp"

namespace {

using namespace lbdem;
using namespace lbdem::lbm;
using lattice::D2Q9;

struct Outcome {
  bool stopped = false;
  std::string what;
  long long step = 0;
  double max_speed = 0;
};

template <class C>
Outcome lbmpy_cavity(C c) {
  Fluid<D2Q9, double, C, AA> f(lbdem_test::cavity_domain(40, 0.05), c);
  MonitorSettings m;
  m.every = 10;
  f.set_monitor(m);
  Outcome o;
  try {
    f.run(1000);
    o.max_speed = f.last_max_speed();
  } catch (const StabilityError& e) {
    o.stopped = true;
    o.what = e.what();
    o.step = e.step();
  }
  return o;
}

TEST(Monitor, StopsBGKOnLbmpysExtremeCavity) {
  std::vector<std::string> warnings;
  auto old = set_warning_handler([&](const std::string& w) { warnings.push_back(w); });
  const Outcome bgk = lbmpy_cavity(BGK<D2Q9, double>(0.500025));
  const Outcome trt = lbmpy_cavity(TRT<D2Q9, double>(0.500025));
  const Outcome mrt = lbmpy_cavity(MRT<D2Q9, double>(0.500025));
  set_warning_handler(old);
  std::printf("[extreme] BGK: %s\n", bgk.stopped ? bgk.what.c_str() : "ran 1000 steps");
  for (const Outcome* o : {&trt, &mrt}) {
    const std::string ran = "ran 1000 steps, max |u| " + std::to_string(o->max_speed);
    std::printf("[extreme] %s: %s\n", o == &trt ? "TRT" : "MRT",
                o->stopped ? o->what.c_str() : ran.c_str());
  }
  ASSERT_TRUE(bgk.stopped);
  EXPECT_EQ(bgk.what.rfind("lbdem: run stopped at step ", 0), 0U) << bgk.what;
  EXPECT_NE(bgk.what.find(", cell ("), std::string::npos) << bgk.what;
  EXPECT_NE(bgk.what.find("(bgk, tau = 0.500025)"), std::string::npos) << bgk.what;
  EXPECT_LE(bgk.step, 1000);
  // The BGK constructor warned about tau < 0.51.
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("BGK with tau = 0.500025 < 0.51"), std::string::npos);
}

TEST(Monitor, NonFiniteCellIsReportedWithItsPlace) {
  Domain<2> d;
  d.size = {16, 16, 1};
  Fluid<D2Q9, double, BGK<D2Q9, double>, TwoGrid> f(d, BGK<D2Q9, double>(0.8));
  MonitorSettings m;
  m.every = 1;
  f.set_monitor(m);
  f.run(3);
  double bad[9];
  f.populations(f.grid().cell(5, 7), bad);
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  f.set_populations(f.grid().cell(5, 7), bad);
  try {
    f.step();
    FAIL() << "no StabilityError";
  } catch (const StabilityError& e) {
    EXPECT_EQ(e.step(), 4);
    // NaN spreads one cell per step; the first bad cell in memory order is reported.
    EXPECT_EQ(e.place(), "cell (4, 6)");
    EXPECT_EQ(e.cause().rfind("density is not finite", 0), 0U) << e.cause();
  }
}

TEST(Monitor, SpeedAboveTheLimitIsAnErrorAndAbovePointOneAWarning) {
  Domain<2> d;
  d.size = {8, 8, 1};
  std::vector<std::string> warnings;
  auto old = set_warning_handler([&](const std::string& w) { warnings.push_back(w); });
  {
    Fluid<D2Q9, double, TRT<D2Q9, double>> f(d, TRT<D2Q9, double>(0.8));
    f.initialize(1.0, {0.12, 0, 0});
    f.run(300);  // checks at 100, 200, 300: one warning only
  }
  set_warning_handler(old);
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_NE(warnings[0].find("exceeds 0.1 at step 100"), std::string::npos) << warnings[0];

  Fluid<D2Q9, double, TRT<D2Q9, double>> g(d, TRT<D2Q9, double>(0.8));
  g.initialize(1.0, {0.3, 0.05, 0});
  try {
    g.run(100);
    FAIL() << "no StabilityError";
  } catch (const StabilityError& e) {
    EXPECT_EQ(e.step(), 100);
    EXPECT_EQ(e.place(), "cell (0, 0)");
    EXPECT_NE(e.cause().find("lattice speed |u| = 0.304"), std::string::npos) << e.cause();
    EXPECT_NE(e.cause().find("exceeds the limit 0.288675"), std::string::npos) << e.cause();
  }
}

TEST(Monitor, KeepLastGoodRestoresTheLastCheckedState) {
  Domain<2> d;
  d.size = {12, 12, 1};
  Fluid<D2Q9, double, BGK<D2Q9, double>, AA> f(d, BGK<D2Q9, double>(0.8));
  MonitorSettings m;
  m.every = 100;
  m.keep_last_good = true;
  f.set_monitor(m);
  f.initialize(1.0, {0.01, 0, 0});
  f.run(250);
  double bad[9];
  f.populations(f.grid().cell(3, 3), bad);
  bad[0] = std::numeric_limits<double>::infinity();
  f.set_populations(f.grid().cell(3, 3), bad);
  try {
    f.run(100);
    FAIL() << "no StabilityError";
  } catch (const StabilityError& e) {
    EXPECT_EQ(e.step(), 300);
    EXPECT_NE(e.cause().find("[fields restored to step 200]"), std::string::npos) << e.cause();
  }
  EXPECT_EQ(f.steps(), 200);
  EXPECT_NEAR(f.velocity(3, 3)[0], 0.01, 1e-12);  // finite, the uniform flow of step 200
  EXPECT_NO_THROW(f.run(100));                    // and the run can go on from there
}

TEST(Monitor, BadSettingsAreInputErrors) {
  Domain<2> d;
  d.size = {4, 4, 1};
  Fluid<D2Q9, double, BGK<D2Q9, double>> f(d, BGK<D2Q9, double>(0.8));
  MonitorSettings m;
  m.every = -1;
  try {
    f.set_monitor(m);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("monitor interval every = -1 must be >= 0"),
              std::string::npos);
  }
}

}  // namespace
