#pragma once
// Test helpers: particle and contact arrays (structure of arrays) with their CG views.
#include <array>
#include <numbers>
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

// 3 x 3 columns of n_z spheres (d = 1) touching vertically and laterally, periodic in x and y.
// Vertical contact above layer k carries the weight of the n_z - k - 1 spheres above; the floor
// carries n_z; lateral contacts in layer k carry m g (n_z - k - ½) so that the stress is
// isotropic. At slab centres the stress then equals the weight of material above per area.
struct Column {
  static constexpr double pi = std::numbers::pi;
  Particles<3> p;
  Contacts<3> c;
  int nz = 12;
  double m = 1.3, g = 9.81, d = 1, r = 0.5;
  Column() {
    auto id = [](int i, int j, int k) { return static_cast<index_t>(i + 3 * (j + 3 * k)); };
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) p.add({i + 0.5, j + 0.5, k + 0.5}, {0, 0, 0}, r, m);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          const double x = i + 0.5, y = j + 0.5, z = k + 0.5;
          if (k == 0) c.add(id(i, j, k), -1, {x, y, 0}, {0, 0, m * g * nz}, {0, 0, r}, {0, 0, 0});
          if (k + 1 < nz)  // force on the upper sphere from the lower one
            c.add(id(i, j, k + 1), id(i, j, k), {x, y, z + r}, {0, 0, m * g * (nz - k - 1)},
                  {0, 0, r}, {0, 0, -r});
          const double fh = m * g * (nz - k - 0.5);
          // Right (x) and back (y) neighbours, across the periodic boundary for the last column;
          // force on this sphere from the neighbour pushes it back (-x / -y).
          c.add(id(i, j, k), id((i + 1) % 3, j, k), {x + r, y, z}, {-fh, 0, 0}, {-r, 0, 0},
                {r, 0, 0});
          c.add(id(i, j, k), id(i, (j + 1) % 3, k), {x, y + r, z}, {0, -fh, 0}, {0, -r, 0},
                {0, r, 0});
        }
  }
  /// Weight of material above height z per unit area.
  [[nodiscard]] double weight_above(double z) const {
    double w = 0;
    for (int k = 0; k < nz; ++k) {
      const double u = z - (k + 0.5);
      if (u <= -r)
        w += 1;
      else if (u < r) {
        const double h = r - u;
        w += pi * h * h * (3 * r - h) / 3 / (4.0 / 3.0 * pi * r * r * r);
      }
    }
    return w * m * g / (d * d);
  }
  [[nodiscard]] double slab_weight(double z0, double z1) const {  // mean over [z0, z1]
    double s = 0;
    const int n = 4000;
    for (int q = 0; q < n; ++q) s += weight_above(z0 + (q + 0.5) * (z1 - z0) / n);
    return s / n;
  }
};

}  // namespace cgtest
