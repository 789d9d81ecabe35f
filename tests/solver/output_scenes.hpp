#pragma once
// Small coupled scenes whose state solver/output.hpp writes: a 2D partially saturated one (disks,
// one of them fixed, a solid obstacle cell block, the DEM box's lower corner off the origin) and
// a 3D bounce-back one, each run a few steps so that every array holds non-trivial values; and
// the fluid arrays write_fluid must give for them, computed here cell by cell.
#include <cmath>
#include <vector>

#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"

namespace lbdem::test {

using OutPsm2 = solver::Model<double, lattice::D2Q9, lbm::BGK<lattice::D2Q9, double>, lbm::AA,
                              dem::PaperLaw, coupling::Psm<coupling::PlaneCut>>;
using OutBb3 = solver::Model<double, lattice::D3Q19, lbm::BGK<lattice::D3Q19, double>, lbm::AA,
                             dem::PaperLaw, coupling::BounceBack<coupling::ForceWen>>;

inline dem::Material<double> out_glass() {
  dem::Material<double> m;
  m.density = 2500;
  m.stiffness = 1.0;
  m.restitution = 0.5;
  return m;
}

struct OutScene2 {
  static constexpr double dx = 1e-4, tau = 0.8, nu = 1e-6;
  static constexpr double dt = (tau - 0.5) / 3 * dx * dx / nu;
  solver::Solver<OutPsm2> s;
  OutScene2() : s(box(), fluid_box(), {dx, dt, 1000}, lbm::BGK<lattice::D2Q9, double>(tau)) {
    const int m = s.dem().add_material(out_glass());
    const int m2 = s.dem().add_material(out_glass());
    s.dem().add_particle(Vec<double, 2>(0.01 + 6e-4, -0.02 + 7e-4), Vec<double, 2>(2e-3, -1e-3),
                         3.5e-4, m);
    s.dem().add_particle(Vec<double, 2>(0.01 + 1.5e-3, -0.02 + 1.3e-3), Vec<double, 2>(-1e-3, 0),
                         3.1e-4, m2);
    s.dem().add_particle(Vec<double, 2>(0.01 + 1.2e-3, -0.02 + 3e-4), Vec<double, 2>::Zero(),
                         2.5e-4, m);
    s.dem().particles.fix(2);
    s.settings.min_cells_per_diameter = 4;  // small on purpose: no resolution warning
    s.dem().particles.set_omega(0, dem::Ang<double, 2>::Constant(5.0));
    s.gravity = Vec<double, 2>(0.5, -2.0);
    s.run(5);
  }
  static dem::Domain<double, 2> box() {
    dem::Domain<double, 2> b;
    b.lo = Vec<double, 2>(0.01, -0.02);
    b.hi = b.lo + Vec<double, 2>(20 * dx, 16 * dx);
    b.periodic = {true, false};
    return b;
  }
  static lbm::Domain<2> fluid_box() {
    lbm::Domain<2> d;
    d.size = {20, 16, 1};
    d.set(lbm::Face::y_lo, lbm::FaceCondition::no_slip());
    d.set(lbm::Face::y_hi, lbm::FaceCondition::no_slip());
    d.solid = [](index_t x, index_t y, index_t) { return x >= 16 && x < 18 && y >= 10 && y < 12; };
    return d;
  }
};

struct OutScene3 {
  static constexpr double dx = 1e-4, tau = 0.8, nu = 1e-6;
  static constexpr double dt = (tau - 0.5) / 3 * dx * dx / nu;
  solver::Solver<OutBb3> s;
  OutScene3() : s(box(), fluid_box(), {dx, dt, 1000}, lbm::BGK<lattice::D3Q19, double>(tau)) {
    const int m = s.dem().add_material(out_glass());
    s.dem().add_particle(Vec<double, 3>(6e-4, 6e-4, 4e-4), Vec<double, 3>(1e-3, -2e-3, 5e-4),
                         2.6e-4, m);
    s.dem().particles.set_omega(0, dem::Ang<double, 3>(1.0, -2.0, 3.0));
    s.settings.min_cells_per_diameter = 4;  // small on purpose: no resolution warning
    s.gravity = Vec<double, 3>(0, 0, -9.81);
    s.run(3);
  }
  static dem::Domain<double, 3> box() {
    dem::Domain<double, 3> b;
    b.hi = Vec<double, 3>(12 * dx, 12 * dx, 8 * dx);
    b.periodic = {true, true, false};
    return b;
  }
  static lbm::Domain<3> fluid_box() {
    lbm::Domain<3> d;
    d.size = {12, 12, 8};
    d.set(lbm::Face::z_lo, lbm::FaceCondition::no_slip());
    d.set(lbm::Face::z_hi, lbm::FaceCondition::no_slip());
    return d;
  }
};

/// The fluid arrays as write_fluid defines them, computed here cell by cell.
struct Expected {
  std::vector<double> p, rho, u, solid;
  std::vector<double> fluid;
};
template <class Sol>
Expected expected_fluid(const Sol& s) {
  constexpr int D = Sol::D;
  const auto& f = s.fluid();
  const auto& g = f.grid();
  const auto& un = s.units();
  const double vs = un.dx / un.dt, ps = (1.0 / 3.0) * un.rho * vs * vs;
  Expected e;
  for (index_t z = 0; z < (D == 3 ? g.size(2) : 1); ++z)
    for (index_t y = 0; y < g.size(1); ++y)
      for (index_t x = 0; x < g.size(0); ++x) {
        const index_t c = g.cell(x, y, z);
        if constexpr (requires { s.coupling().solid_fraction(c); })
          e.solid.push_back(s.coupling().solid_fraction(c));
        else
          e.solid.push_back(s.coupling().is_solid(c) ? 1.0 : 0.0);
        e.fluid.push_back(f.is_fluid(c) ? 1 : 0);
        if (!f.is_fluid(c)) {
          e.p.push_back(0), e.rho.push_back(un.rho);
          for (int a = 0; a < 3; ++a) e.u.push_back(0);
          continue;
        }
        const auto m = f.macro(c);
        e.p.push_back((m.rho - 1.0) * ps);
        e.rho.push_back(m.rho * un.rho);
        for (int a = 0; a < 3; ++a) e.u.push_back(a < D ? m.u[std::size_t(a)] * vs : 0.0);
      }
  return e;
}

}  // namespace lbdem::test
