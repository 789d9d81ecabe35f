#pragma once
// A table of named CG fields over the RVEs of one snapshot, with a flag word per RVE saying which
// quantities are undefined there. An undefined value is stored as 0 (never NaN) and each column
// names the flags that make it undefined.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

namespace lbdem::cg {

/// Why a value is undefined in an RVE (bits of FieldTable::flags).
enum Undefined : std::uint32_t {
  empty = 1u,        ///< no particle in the RVE
  no_gradient = 2u,  ///< no occupied neighbour RVE to difference the velocity with
  no_pressure = 4u,  ///< P <= 0
  no_shear = 8u,     ///< strain rate exactly 0
  dry = 16u,         ///< fluid viscosity 0 (Stokes number infinite)
};

struct FieldTable {
  index_t n = 0;                            ///< RVEs
  std::vector<std::string> names;           ///< column names
  std::vector<std::uint32_t> undefined_if;  ///< per column: flags that make it undefined
  std::vector<double> data;                 ///< column-major: data[col * n + rve]
  std::vector<std::uint32_t> flags;         ///< per RVE
  std::vector<std::uint8_t> missing;        ///< optional, per value: 1 = undefined (averages)

  explicit FieldTable(index_t rves = 0) : n(rves), flags(static_cast<std::size_t>(rves), 0u) {}

  index_t add(std::string name, std::uint32_t undefined_when = 0) {
    names.push_back(std::move(name));
    undefined_if.push_back(undefined_when);
    data.resize(data.size() + static_cast<std::size_t>(n), 0.0);
    if (!missing.empty()) missing.resize(data.size(), 0);
    return static_cast<index_t>(names.size()) - 1;
  }
  [[nodiscard]] index_t columns() const { return static_cast<index_t>(names.size()); }
  [[nodiscard]] index_t find(std::string_view name) const {
    for (index_t k = 0; k < columns(); ++k)
      if (names[k] == name) return k;
    return -1;
  }
  [[nodiscard]] index_t column(std::string_view name) const {
    const index_t k = find(name);
    require(k >= 0, "cg::FieldTable: no field named '", name, "'");
    return k;
  }
  double& at(index_t col, index_t rve) { return data[col * n + rve]; }
  [[nodiscard]] double at(index_t col, index_t rve) const { return data[col * n + rve]; }
  [[nodiscard]] double operator()(std::string_view name, index_t rve) const {
    return at(column(name), rve);
  }
  [[nodiscard]] bool defined(index_t col, index_t rve) const {
    return (flags[rve] & undefined_if[col]) == 0 &&
           (missing.empty() || missing[static_cast<std::size_t>(col * n + rve)] == 0);
  }
  [[nodiscard]] bool defined(std::string_view name, index_t rve) const {
    return defined(column(name), rve);
  }
  /// Sets every undefined value to 0 (called by the field sets after evaluation).
  void zero_undefined() {
    for (index_t k = 0; k < columns(); ++k)
      for (index_t i = 0; i < n; ++i)
        if (!defined(k, i)) at(k, i) = 0;
  }
};

}  // namespace lbdem::cg
