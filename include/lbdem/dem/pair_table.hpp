#pragma once
// The symmetric table of a law's per-material-pair parameters: materials are added once, each
// pair (a, b) is mixed by the law's slots when the later of the two is added (or set explicitly
// with set_pair), and the force passes look pairs up by index.
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/material.hpp"

namespace lbdem::dem {

template <class Law, Real T>
class PairTable {
 public:
  using material_type = MaterialOf<Law, T>;
  using pair_type = PairOf<Law, T>;

  /// Adds a material and returns its id.
  int add(const material_type& m) {
    const int n = n_ + 1;
    Law::check(m, n - 1);
    mats_.push_back(m);
    std::vector<pair_type> grown(static_cast<std::size_t>(n * n));
    for (int a = 0; a < n - 1; ++a)
      for (int b = 0; b < n - 1; ++b) grown[idx(a, b, n)] = pairs_[idx(a, b, n - 1)];
    for (int a = 0; a < n; ++a)
      grown[idx(a, n - 1, n)] = grown[idx(n - 1, a, n)] = Law::mix(mats_[std::size_t(a)], m);
    pairs_ = std::move(grown);
    n_ = n;
    return n - 1;
  }
  /// Adds a flat material (every slot of the law must read it).
  int add(const Material<T>& m) {
    validate_material(m, n_);
    return add(Law::from(m));
  }

  /// Replaces the mixed parameters of pair (a, b) with those of one material `m` paired with
  /// itself (e.g. measured particle–wall values), symmetric.
  void set_pair(int a, int b, const material_type& m) {
    check_id(a), check_id(b);
    Law::check(m, a);
    pairs_[idx(a, b, n_)] = pairs_[idx(b, a, n_)] = Law::mix(m, m);
  }
  void set_pair(int a, int b, const Material<T>& m) {
    check_id(a), check_id(b);
    validate_material(m, a);
    set_pair(a, b, Law::from(m));
  }

  [[nodiscard]] const pair_type& pair(int a, int b) const { return pairs_[idx(a, b, n_)]; }
  [[nodiscard]] const material_type& material(int a) const { return mats_[std::size_t(a)]; }
  [[nodiscard]] int size() const { return n_; }
  void check_id(int a) const {
    require(a >= 0 && a < n_, "material id = ", a, " is not defined; allowed range [0, ", n_ - 1,
            "]");
  }

 private:
  static std::size_t idx(int a, int b, int n) { return std::size_t(a * n + b); }
  std::vector<material_type> mats_;
  std::vector<pair_type> pairs_;
  int n_ = 0;
};

}  // namespace lbdem::dem
