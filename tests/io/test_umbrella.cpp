// Links the io and units umbrellas into a translation unit of their own, next to the per-header
// tests of the same executable: any non-inline definition in a header breaks this link (ODR).
#include "lbdem/io.hpp"
#include "lbdem/units.hpp"

#include <gtest/gtest.h>

namespace {

TEST(Umbrella, IoAndUnitsHeadersLinkTogether) {
  const lbdem::units::Converter c(
      {.dx = 1e-4, .nu = 1e-6, .rho = 1000.0, .velocity = 0.1, .u_lattice = 0.05});
  lbdem::io::Json j = lbdem::io::Json::object();
  j["lattice"] = c.to_json();
  EXPECT_EQ(lbdem::io::Json::parse(j.dump())["lattice"]["tau"].as_double(), c.tau());
}

}  // namespace
