#pragma once
// Shared helpers for the io tests: a fresh scratch folder per test and whole-file reads.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace lbdem_io_test {

inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "lbdem_io_tests" /
             (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

}  // namespace lbdem_io_test
