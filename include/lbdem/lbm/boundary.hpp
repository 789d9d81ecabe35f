#pragma once
// Boundary links, independent of the streaming pattern. For every fluid cell x and direction i
// whose upstream neighbour x - c_i is not a fluid cell, the incoming population f_i(x) has to
// be supplied. Two kinds:
//  - Copy: f_i(x) = f*_j(y) + add, a post-collision population of a fluid cell y (periodic image,
//    bounce-back j = -i with y = x, specular reflection for free slip).
//  - Open: f_i(x) = f_i^eq(rho_g, u_g) + (f*_i(x_f) - f_i^eq(rho_f, u_f)), the
//    non-equilibrium extrapolation from the first fluid cell x_f inward (velocity or pressure).
// The fluid turns these into flat slot indices for each step parity of its streaming pattern.
#include <array>
#include <cstdint>
#include <vector>

#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/domain.hpp"
#include "lbdem/lbm/grid.hpp"

namespace lbdem::lbm {

struct CopyLink {
  index_t x;  ///< receiving fluid cell
  int i;      ///< incoming direction
  index_t y;  ///< fluid cell whose post-collision population j is copied
  int j;
  double add;  ///< moving-wall term
};

struct OpenLink {
  index_t x;
  int i;
  index_t xf;  ///< extrapolation cell
  bool pressure;
  double rho;                 ///< prescribed density (pressure)
  std::array<double, 3> u{};  ///< prescribed velocity (velocity)
};

struct BoundaryLinks {
  std::vector<CopyLink> copies;
  std::vector<OpenLink> opens;
};

/// fluid[cell] != 0 for interior non-solid cells of grid g (padded indexing).
template <lattice::Lattice L>
BoundaryLinks build_links(const Grid<L::D>& g, const Domain<L::D>& dom,
                          const std::vector<std::uint8_t>& fluid) {
  constexpr int D = L::D;
  BoundaryLinks out;
  const auto n = g.sizes();
  auto is_fluid = [&](const std::array<index_t, 3>& p) {
    return g.interior(p[0], p[1], p[2]) &&
           fluid[static_cast<std::size_t>(g.cell(p[0], p[1], p[2]))];
  };
  auto cell_of = [&](const std::array<index_t, 3>& p) { return g.cell(p[0], p[1], p[2]); };
  auto bounce = [&](index_t x, int i, const std::array<double, 3>& uw) {
    double cu = 0;
    for (int a = 0; a < D; ++a) cu += L::c[i][a] * uw[static_cast<std::size_t>(a)];
    out.copies.push_back({x, i, x, L::opposite[i], 2.0 * L::w[i] * cu / L::cs2});
  };
  for (index_t z = 0; z < n[2]; ++z)
    for (index_t y = 0; y < n[1]; ++y)
      for (index_t xx = 0; xx < n[0]; ++xx) {
        const std::array<index_t, 3> p{xx, y, z};
        if (!is_fluid(p)) continue;
        const index_t x = cell_of(p);
        for (int i = 1; i < L::Q; ++i) {
          std::array<index_t, 3> q = p;
          for (int a = 0; a < D; ++a) q[static_cast<std::size_t>(a)] -= L::c[i][a];
          if (is_fluid(q)) continue;
          // Wrap periodic axes; remember which axes are still outside and the winning face.
          int outside = 0;
          int best = -1;
          for (int a = 0; a < D; ++a) {
            auto& qa = q[static_cast<std::size_t>(a)];
            const index_t na = n[static_cast<std::size_t>(a)];
            if (qa >= 0 && qa < na) continue;
            if (dom.periodic(a)) {
              qa = (qa + na) % na;
              continue;
            }
            outside |= 1 << a;
            const int f = 2 * a + (qa < 0 ? 0 : 1);
            if (best < 0 || dom.faces[static_cast<std::size_t>(f)].priority() >
                                dom.faces[static_cast<std::size_t>(best)].priority())
              best = f;
          }
          if (outside == 0) {  // periodic image or interior solid
            if (is_fluid(q))
              out.copies.push_back({x, i, cell_of(q), i, 0.0});
            else
              bounce(x, i, {0, 0, 0});
            continue;
          }
          const FaceCondition& fc = dom.faces[static_cast<std::size_t>(best)];
          using K = FaceCondition::Kind;
          if (fc.kind == K::no_slip || fc.kind == K::moving_wall) {
            bounce(x, i, fc.kind == K::moving_wall ? fc.velocity : std::array<double, 3>{});
          } else if (fc.kind == K::free_slip) {
            // Specular reflection: flip the components along the outside axes.
            int cj[3] = {0, 0, 0};
            std::array<index_t, 3> src = p;
            for (int a = 0; a < D; ++a) {
              const bool flip = (outside >> a) & 1;
              cj[a] = flip ? -L::c[i][a] : L::c[i][a];
              if (!flip) src[static_cast<std::size_t>(a)] -= L::c[i][a];
            }
            int j = -1;
            for (int k = 0; k < L::Q; ++k) {
              bool same = true;
              for (int a = 0; a < D; ++a) same = same && L::c[k][a] == cj[a];
              if (same) j = k;
            }
            for (int a = 0; a < D; ++a) {
              auto& sa = src[static_cast<std::size_t>(a)];
              const index_t na = n[static_cast<std::size_t>(a)];
              if (dom.periodic(a)) sa = (sa + na) % na;
            }
            if (is_fluid(src))
              out.copies.push_back({x, i, cell_of(src), j, 0.0});
            else
              bounce(x, i, {0, 0, 0});
          } else {  // velocity or pressure: extrapolate from the first fluid cell inward
            const int a = best / 2;
            std::array<index_t, 3> xf = q;
            xf[static_cast<std::size_t>(a)] =
                (best % 2 == 0) ? 0 : n[static_cast<std::size_t>(a)] - 1;
            if (!is_fluid(xf)) {
              bounce(x, i, {0, 0, 0});
              continue;
            }
            OpenLink ol{x, i, cell_of(xf), fc.kind == K::pressure, fc.density, fc.velocity};
            if (fc.kind == K::velocity && fc.profile) ol.u = fc.profile(q[0], q[1], q[2]);
            out.opens.push_back(ol);
          }
        }
      }
  return out;
}

}  // namespace lbdem::lbm
