#pragma once
// Collects lbdem warnings for the lifetime of the object (tests only).
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem_units_test {

struct WarningCapture {
  WarningCapture()
      : previous(lbdem::set_warning_handler([this](const std::string& m) { seen.push_back(m); })) {}
  ~WarningCapture() { lbdem::set_warning_handler(previous); }
  WarningCapture(const WarningCapture&) = delete;
  WarningCapture& operator=(const WarningCapture&) = delete;
  std::vector<std::string> seen;
  lbdem::WarningHandler previous;
};

}  // namespace lbdem_units_test
