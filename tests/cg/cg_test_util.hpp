#pragma once
// Test helpers: particle and contact arrays (structure of arrays) with their CG views.
#include <array>
#include <vector>

#include "lbdem/cg/view.hpp"

namespace cgtest {

using lbdem::index_t;

template <int D>
struct Particles {
  std::array<std::vector<double>, D> x, v;
  std::vector<double> r, m;
  void add(const std::array<double, D>& pos, const std::array<double, D>& vel, double radius,
           double mass) {
    for (int a = 0; a < D; ++a) x[a].push_back(pos[a]), v[a].push_back(vel[a]);
    r.push_back(radius);
    m.push_back(mass);
  }
  [[nodiscard]] index_t size() const { return static_cast<index_t>(r.size()); }
  [[nodiscard]] lbdem::cg::ParticleView<double, D> view() const {
    lbdem::cg::ParticleView<double, D> p;
    p.n = size();
    for (int a = 0; a < D; ++a) {
      p.x.c[a] = {x[a].data(), 1};
      p.v.c[a] = {v[a].data(), 1};
    }
    p.radius = {r.data(), 1};
    p.mass = {m.data(), 1};
    return p;
  }
};

template <int D>
struct Contacts {
  std::vector<index_t> i, j;
  std::array<std::vector<double>, D> c, f, bi, bj;
  bool branches = false;
  void add(index_t a, index_t b, const std::array<double, D>& point,
           const std::array<double, D>& force) {
    i.push_back(a);
    j.push_back(b);
    for (int k = 0; k < D; ++k) c[k].push_back(point[k]), f[k].push_back(force[k]);
  }
  void add(index_t a, index_t b, const std::array<double, D>& point,
           const std::array<double, D>& force, const std::array<double, D>& branch_i,
           const std::array<double, D>& branch_j) {
    add(a, b, point, force);
    branches = true;
    for (int k = 0; k < D; ++k) bi[k].push_back(branch_i[k]), bj[k].push_back(branch_j[k]);
  }
  [[nodiscard]] lbdem::cg::ContactView<double, D> view() const {
    lbdem::cg::ContactView<double, D> v;
    v.n = static_cast<index_t>(i.size());
    v.i = {i.data(), 1};
    v.j = {j.data(), 1};
    for (int k = 0; k < D; ++k) {
      v.point.c[k] = {c[k].data(), 1};
      v.force.c[k] = {f[k].data(), 1};
      if (branches) {
        v.branch_i.c[k] = {bi[k].data(), 1};
        v.branch_j.c[k] = {bj[k].data(), 1};
      }
    }
    return v;
  }
};

}  // namespace cgtest
