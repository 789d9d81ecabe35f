#include "lbdem/io/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace {

using lbdem::io::Progress;

TEST(Progress, PrintsAtTheIntervalWithRatesAndEta) {
  double now = 100.0;  // injected wall clock
  std::ostringstream out;
  Progress p(10000, {.interval = 10.0, .cells = 1e6, .particles = 3e4, .out = &out, .clock = [&] {
                       return now;
                     }});
  now = 105.0;
  EXPECT_FALSE(p.update(500, 0.025));  // 5 s < interval
  now = 130.0;
  EXPECT_TRUE(p.update(1200, 0.06));  // 30 s: 40 steps/s, 8800 left -> 220 s
  EXPECT_EQ(out.str(),
            "step 1200/10000 (12.0 %)  t = 0.06 s  wall 30.0 s  ETA 3.7 min  40 steps/s  40 MLUPS  "
            "1.2e+06 particle-steps/s\n");
  now = 135.0;
  EXPECT_FALSE(p.update(1400, 0.07));
  now = 7300.0;
  out.str("");
  p.finish(10000, 0.5);
  EXPECT_EQ(out.str(),
            "step 10000/10000 (100.0 %)  t = 0.5 s  wall 2.00 h  1.389 steps/s  1.389 MLUPS  "
            "4.167e+04 particle-steps/s (done)\n");
}

TEST(Progress, OpenEndedRunAndBadInput) {
  double now = 0.0;
  std::ostringstream out;
  Progress p(0, {.interval = 0.0, .out = &out, .clock = [&] { return now; }});
  now = 2.0;
  EXPECT_TRUE(p.update(10, 1.0));
  EXPECT_EQ(out.str(), "step 10  t = 1 s  wall 2.0 s  5 steps/s\n");
  EXPECT_THROW(Progress(-1), lbdem::InputError);
  EXPECT_THROW(Progress(1, {.interval = -1.0}), lbdem::InputError);
}

}  // namespace
