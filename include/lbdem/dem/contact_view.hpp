#pragma once
// Contact export for coarse-graining (cg reads views, never the solver). One record per active
// contact: particle–particle (wall = −1) or particle–wall (j = −1). Forces act on body i; the
// force on j is minus it. Branch vectors point from each body's centre to the contact point
// (for a wall, branch_j is zero); on periodic axes x_j is the image nearest to x_i.
#include <vector>

#include "lbdem/core/types.hpp"

namespace lbdem::dem {

template <Real T, int D>
struct ContactRecord {
  index_t i = -1, j = -1;
  int wall = -1;
  Vec<T, D> point, normal;           ///< contact point; unit normal from j (or the wall) to i
  Vec<T, D> f_normal, f_tangential;  ///< on i
  Vec<T, D> branch_i, branch_j;      ///< contact point minus centre of i / of j
  T overlap = 0;
};

/// The same records as a structure of arrays (fill with System::export_contacts).
template <Real T, int D>
struct ContactView {
  std::vector<index_t> i, j;
  std::vector<int> wall;
  std::vector<Vec<T, D>> point, normal, f_normal, f_tangential, branch_i, branch_j;
  std::vector<T> overlap;

  [[nodiscard]] index_t size() const { return static_cast<index_t>(i.size()); }
  void clear() {
    i.clear(), j.clear(), wall.clear(), point.clear(), normal.clear(), f_normal.clear();
    f_tangential.clear(), branch_i.clear(), branch_j.clear(), overlap.clear();
  }
  void push(const ContactRecord<T, D>& r) {
    i.push_back(r.i), j.push_back(r.j), wall.push_back(r.wall), point.push_back(r.point);
    normal.push_back(r.normal), f_normal.push_back(r.f_normal);
    f_tangential.push_back(r.f_tangential), branch_i.push_back(r.branch_i);
    branch_j.push_back(r.branch_j), overlap.push_back(r.overlap);
  }
};

}  // namespace lbdem::dem
