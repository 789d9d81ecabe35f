#pragma once
// Bitwise comparison of simulation states for the restart tests: every particle array, every
// population, and the bytes of two checkpoint files (which hold every saved record at once).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "lbdem/dem/particles.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace lbdem_test {

/// A fixture that runs its test on one OpenMP thread and restores the count after it.
class OneThread : public ::testing::Test {
 protected:
#if defined(_OPENMP)
  void SetUp() override { before_ = omp_get_max_threads(), omp_set_num_threads(1); }
  void TearDown() override { omp_set_num_threads(before_); }
  int before_ = 1;
#endif
};

/// Whether two arrays hold the same bits (memcmp, not ==: -0.0 vs 0.0 and NaN payloads count).
template <class A>
bool same_bits(const A& a, const A& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

/// Expects every array of two particle sets to hold the same bits.
template <class T, int D>
void expect_same_particles(const lbdem::dem::Particles<T, D>& a,
                           const lbdem::dem::Particles<T, D>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t d = 0; d < std::size_t(D); ++d) {
    EXPECT_TRUE(same_bits(a.x[d], b.x[d])) << "x" << d;
    EXPECT_TRUE(same_bits(a.v[d], b.v[d])) << "v" << d;
    EXPECT_TRUE(same_bits(a.f[d], b.f[d])) << "f" << d;
    EXPECT_TRUE(same_bits(a.f_ext[d], b.f_ext[d])) << "f_ext" << d;
  }
  for (std::size_t d = 0; d < std::size_t(lbdem::dem::rot_dim<D>); ++d) {
    EXPECT_TRUE(same_bits(a.w[d], b.w[d])) << "w" << d;
    EXPECT_TRUE(same_bits(a.t[d], b.t[d])) << "t" << d;
    EXPECT_TRUE(same_bits(a.t_ext[d], b.t_ext[d])) << "t_ext" << d;
  }
  EXPECT_TRUE(same_bits(a.radius, b.radius));
  EXPECT_TRUE(same_bits(a.mass, b.mass));
  EXPECT_TRUE(same_bits(a.inertia, b.inertia));
  EXPECT_TRUE(same_bits(a.inv_mass, b.inv_mass));
  EXPECT_TRUE(same_bits(a.inv_inertia, b.inv_inertia));
  EXPECT_TRUE(same_bits(a.material, b.material));
}

/// Expects two fluids' population arrays (both AA parities' slots) to hold the same bits.
template <class F>
void expect_same_populations(const F& a, const F& b) {
  ASSERT_EQ(a.data_size(), b.data_size());
  EXPECT_EQ(a.parity(), b.parity());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.data_size() * sizeof(*a.data())))
      << "populations differ";
}

inline std::vector<char> file_bytes(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

/// A scratch folder for one test's files.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto d = std::filesystem::path(LBDEM_TEST_OUTPUT_DIR) / "checkpoint_scratch" / name;
  std::filesystem::create_directories(d);
  return d;
}

/// Runs f() and expects an exception of type E whose message contains `text`.
template <class E, class F>
void expect_error_with(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "expected an error containing \"" << text << "\"";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

}  // namespace lbdem_test
