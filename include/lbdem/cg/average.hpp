#pragma once
// Averages of FieldTables: over the snapshots of a time window, or over the runs of an ensemble
// (add each run's time average). Per field and RVE: the mean of the defined samples and its
// standard error s/√n (undefined with fewer than 2 samples). Successive snapshots are correlated,
// so for a time window the standard error is a lower bound unless the snapshots are further apart
// than the correlation time; runs of an ensemble are independent. A value with no defined sample
// stays undefined (FieldTable::missing) and is written as 0.
#include <cmath>
#include <vector>

#include "lbdem/cg/table.hpp"

namespace lbdem::cg {

class FieldAverage {
 public:
  void add(const FieldTable& t) {
    if (count_.empty()) {
      proto_ = t;
      mean_.assign(t.data.size(), 0.0);
      m2_.assign(t.data.size(), 0.0);
      count_.assign(t.data.size(), 0);
    }
    require(t.n == proto_.n && t.names == proto_.names, "cg::FieldAverage: table with ", t.n,
            " RVEs and ", t.columns(), " fields does not match the first (", proto_.n, " RVEs, ",
            proto_.columns(), " fields)");
    for (index_t k = 0; k < t.columns(); ++k)
      for (index_t i = 0; i < t.n; ++i)
        if (t.defined(k, i)) {
          // Welford's update: the variance never comes from a difference of large sums.
          const auto q = static_cast<std::size_t>(k * t.n + i);
          count_[q] += 1;
          const double delta = t.data[q] - mean_[q];
          mean_[q] += delta / static_cast<double>(count_[q]);
          m2_[q] += delta * (t.data[q] - mean_[q]);
        }
    ++samples_;
  }
  [[nodiscard]] index_t samples() const { return samples_; }

  /// Mean per field and RVE; a value with no defined sample is undefined.
  [[nodiscard]] FieldTable mean() const { return result(false); }
  /// Standard error of the mean (undefined with fewer than 2 defined samples).
  [[nodiscard]] FieldTable standard_error() const { return result(true); }

 private:
  FieldTable result(bool se) const {
    require(samples_ > 0, "cg::FieldAverage: no table was added");
    FieldTable t(proto_.n);
    for (index_t k = 0; k < proto_.columns(); ++k) t.add(proto_.names[k], 0);
    t.missing.assign(t.data.size(), 0);
    for (std::size_t q = 0; q < mean_.size(); ++q) {
      const double n = static_cast<double>(count_[q]);
      t.missing[q] = (se ? n < 2 : n < 1) ? 1 : 0;
      if (!se)
        t.data[q] = n > 0 ? mean_[q] : 0.0;
      else if (n > 1)
        t.data[q] = std::sqrt(m2_[q] / (n - 1) / n);
    }
    return t;
  }

 public:
  /// Defined samples behind each value (column-major like FieldTable::data).
  [[nodiscard]] const std::vector<index_t>& count() const { return count_; }

 private:
  FieldTable proto_;
  std::vector<double> mean_, m2_;  ///< running mean and Σ (x - mean)² (Welford)
  std::vector<index_t> count_;
  index_t samples_ = 0;
};

}  // namespace lbdem::cg
