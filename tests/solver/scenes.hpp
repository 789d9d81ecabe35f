#pragma once
// Scenes shared by the solver's fast tests and its validation tests.
#include <cmath>

#include "lbdem/lbm.hpp"
#include "lbdem/solver.hpp"

namespace lbdem::test {
using lattice::D3Q19;
using Psm3 = solver::Model<
    double, D3Q19, lbm::BGK<D3Q19, double>, lbm::AA, dem::PaperLaw,
    coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski>>;

inline dem::Material<double> glass() {
  dem::Material<double> m;
  m.density = 2500;
  m.stiffness = 1.0;  // soft: t_c ~ 0.7 ms, a few DEM sub-steps per LBM step
  m.restitution = 0.5;
  return m;
}

// A bed of spheres resting on the floor of a closed tank of still water (buoyancy mode: the fluid
// carries no gravity, the particles feel (m − ρ_f V) g). Placed at their equilibrium overlap,
// contact force and buoyant weight balance exactly, and at rest the fluid must add nothing: the
// particles stay at rest to round-off (the scale of motion would be sqrt(g d) ~ 0.09 m/s).
using BounceBack3 = solver::Model<double, D3Q19, lbm::BGK<D3Q19, double>, lbm::AA, dem::PaperLaw,
                                  coupling::BounceBack<coupling::ForceWen>>;

/// Fluid + particle momentum of a coupled solver (SI; per unit depth in 2D). Bounce-back's solid
/// nodes hold no fluid and are skipped.
template <class Solver>
auto total_momentum(Solver& s) {
  using L = typename Solver::fluid_type::lattice_type;
  constexpr int D = L::D;
  Vec<double, D> p = Vec<double, D>::Zero();
  auto& fluid = s.fluid();
  for (const auto& r : fluid.runs())
    for (index_t c = r.begin; c < r.end; ++c) {
      if constexpr (requires { s.coupling().is_solid(c); })
        if (s.coupling().is_solid(c)) continue;
      double f[L::Q];
      fluid.populations(c, f);
      for (int i = 0; i < L::Q; ++i)
        for (int a = 0; a < D; ++a) p[a] += f[i] * L::c[i][a];
    }
  const auto& u = s.units();
  p *= u.rho * std::pow(u.dx, D + 1) / u.dt;  // ρ Δx^D per population, times Δx/Δt
  const auto& P = s.dem().particles;
  for (index_t i = 0; i < P.size(); ++i) p += P.mass[std::size_t(i)] * P.velocity(i);
  return p;
}

/// A floor wall (normal +z in 3D) of material m.
template <class Solver>
void add_floor(Solver& s, int m) {
  dem::Wall<double, 3> floor;
  floor.point = Vec<double, 3>::Zero();
  floor.normal = Vec<double, 3>::UnitZ();
  floor.material = m;
  s.dem().add_wall(floor);
}

template <class Model = Psm3>
struct Tank {
  solver::Solver<Model> s;
  Tank(index_t nx, index_t nz, double dx, double tau, double nu)
      : s(dem_box(nx, nz, dx), fluid_box(nx, nz), {dx, (tau - 0.5) / 3 * dx * dx / nu, 1000},
          lbm::BGK<D3Q19, double>(tau)) {}
  static dem::Domain<double, 3> dem_box(index_t nx, index_t nz, double dx) {
    dem::Domain<double, 3> d;
    d.lo = Vec<double, 3>::Zero();
    d.hi = Vec<double, 3>(double(nx) * dx, double(nx) * dx, double(nz) * dx);
    d.periodic = {true, true, false};
    return d;
  }
  static lbm::Domain<3> fluid_box(index_t nx, index_t nz) {
    lbm::Domain<3> d;
    d.size = {nx, nx, nz};
    d.set(lbm::Face::z_lo, lbm::FaceCondition::no_slip());
    d.set(lbm::Face::z_hi, lbm::FaceCondition::no_slip());
    return d;
  }
};

template <class Model = Psm3>
double bed_max_speed(long steps) {
  const double dx = 1e-4, r = 4e-4;
  Tank<Model> t(24, 16, dx, 0.8, 1e-6);
  auto& s = t.s;
  auto mat = glass();
  mat.stiffness = 20;
  // The tangential contact spring must be damped: its period (~2 ms here, and far shorter in
  // real scenes) is comparable to or shorter than the LBM step over which the drag is held fixed,
  // and a drag lagging by ~half a period feeds the oscillation (undamped, a 1e-22 m/s seed grew
  // e-fold every ~55 steps to 3e-6 m/s at step 2000). See docs/guide-coupling.md.
  mat.tangential_damping_ratio = 1;
  const int m = s.dem().add_material(mat);
  add_floor(s, m);
  s.gravity = Vec<double, 3>(0, 0, -9.81);
  const double mass = 2500 * 4.0 / 3 * M_PI * r * r * r;
  const double delta = (mass - 1000 * 4.0 / 3 * M_PI * r * r * r) * 9.81 / mat.stiffness;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      s.dem().add_particle(Vec<double, 3>((6 + 12 * i) * dx, (6 + 12 * j) * dx, r - delta),
                           Vec<double, 3>::Zero(), r, m);
  s.run(steps);
  double vmax = 0;
  for (index_t i = 0; i < 4; ++i) vmax = std::max(vmax, s.dem().particles.velocity(i).norm());
  return vmax;
}

}  // namespace lbdem::test
