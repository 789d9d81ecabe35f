#include "lbdem/core/error.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

TEST(Require, ThrowsInputErrorWithTheStreamedMessage) {
  const double tau = 0.4;
  try {
    lbdem::require(tau > 0.5, "tau = ", tau, " must be > 1/2");
    FAIL() << "require did not throw";
  } catch (const lbdem::InputError& e) {
    EXPECT_STREQ(e.what(), "lbdem: tau = 0.4 must be > 1/2");
  }
  EXPECT_NO_THROW(lbdem::require(true, "never shown"));
}

TEST(StabilityError, CarriesStepPlaceAndCause) {
  const lbdem::StabilityError e(42, "cell (3, 4)", "density is NaN");
  EXPECT_EQ(e.step(), 42);
  EXPECT_EQ(e.place(), "cell (3, 4)");
  EXPECT_EQ(e.cause(), "density is NaN");
  EXPECT_STREQ(e.what(), "lbdem: run stopped at step 42, cell (3, 4): density is NaN");
}

TEST(Warning, GoesToTheInstalledHandlerAndTheOldOneComesBack) {
  std::vector<std::string> seen;
  auto old = lbdem::set_warning_handler([&](const std::string& m) { seen.push_back(m); });
  lbdem::warn("tau close to 1/2");
  lbdem::set_warning_handler(old);
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0], "tau close to 1/2");
}

}  // namespace
