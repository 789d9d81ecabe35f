#pragma once
// Stokes drag on a fixed sphere in a periodic simple cubic array (Zick & Homsy 1982, J. Fluid
// Mech. 115:13), the PSM's standard validation, or on N fixed spheres of one radius at given
// centres (a random array, after van der Hoef, Beetstra & Kuipers 2005). Lattice units throughout.
//
// One sphere of radius a (cells) sits in a periodic cube of L cells (or N spheres: `centres`); a
// uniform body force g drives the fluid; at steady state the dimensionless drag per sphere is
//     K = F / (6 π μ a U),   F = g L³ / N,   U = (1/L³) Σ_cells u_x  (superficial velocity),
// μ = ρ̄ ν. F = g L³ is Zick & Homsy's force per sphere, −∇p L³: a body force g acting on the
// fluid gives the same velocity field as a mean pressure gradient ∇p = −ρ g, and the sphere then
// feels −∇p over the whole cell (its drag plus the "buoyancy" of the gradient on its volume).
// The force the scheme reports and the drive the fluid receives (Σ (1 − B) g for the PSM, g times
// the fluid cells for bounce-back) are returned too, as a check. Scheme: any coupling slot with a
// `state<L, T>` (Psm<...>, BounceBack<...>); the forcing scheme (Guo by default; the paper's
// velocity shift) and the fluid's limiter are slots too, so the paper's whole configuration runs.
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/coupling/bounce_back.hpp"
#include "lbdem/coupling/psm_coupling.hpp"
#include "lbdem/dem/vector_ops.hpp"
#include "lbdem/lbm/domain.hpp"
#include "lbdem/lbm/fluid.hpp"
#include "lbdem/lbm/forcing.hpp"
#include "lbdem/lbm/limiter.hpp"

namespace lbdem::coupling {

namespace detail {
/// Bounce-back schemes write their surface links before every fluid step; the PSM acts inside it.
template <class State, class Fluid>
void before_step(State& s, Fluid& f) {
  if constexpr (requires { s.prepare(f); }) s.prepare(f);
}
/// After the step: bounce-back writes its links; the PSM sums its per-cell forces (on demand).
template <class State, class Fluid>
void after_step(State& s, Fluid& f) {
  if constexpr (requires { s.finish(f); }) s.finish(f);
}
template <class State>
void gather_forces(State& s) {
  if constexpr (requires { s.reduce(); }) s.reduce();
}
template <class State>
bool solid_node(const State& s, index_t cell) {
  if constexpr (requires { s.is_solid(cell); })
    return s.is_solid(cell);
  else
    return false;
}
template <class State>
double solid_count(const State& s) {
  if constexpr (requires { s.solid_count(); })
    return double(s.solid_count());
  else
    return 0.0;
}
}  // namespace detail

struct ArrayDragCase {
  index_t cells = 24;              ///< L, the period in cells
  double radius = 4.5;             ///< a in cells
  double tau = 1.0;                ///< relaxation time
  double body_force = 1e-6;        ///< g along x (lattice units)
  long max_steps = 200000;         ///< give up after
  long check_every = 100;          ///< steps between steady-state checks
  double steady_tolerance = 1e-7;  ///< stop when |ΔU|/U over check_every steps falls below
  std::function<void(long, double)> progress;  ///< called with (steps, U) at every check
  /// Sphere centres in cell units (cell c's centre at c); empty: one sphere at the cube's centre.
  /// The spheres must not overlap (periodic images included).
  std::vector<std::array<double, 3>> centres;
};

struct ArrayDragResult {
  double K = 0;               ///< F / (6 π μ a U)
  double U = 0;               ///< superficial velocity
  double force_psm = 0;       ///< x force the coupling reports per sphere
  double force_fluid = 0;     ///< what the fluid receives from the drive
  double phi = 0;             ///< nominal solid fraction N 4/3 π a³ / L³
  double covered_volume = 0;  ///< Σ ε over all spheres (cells; solid nodes for bounce-back)
  long steps = 0;
  bool converged = false;
};

template <lattice::Lattice L, Real T, class Collision, class Scheme,
          class Forcing = lbm::GuoForce<T, 3>, class Limiter = lbm::NoLimiter>
ArrayDragResult periodic_array_drag(const ArrayDragCase& c, Collision collision) {
  static_assert(L::D == 3, "periodic_array_drag: the simple cubic array is a 3D case");
  require(c.cells >= 4, "periodic_array_drag: cells = ", c.cells, " must be >= 4");
  require(c.radius > 0 && 2 * c.radius < double(c.cells),
          "periodic_array_drag: radius = ", c.radius,
          " cells must lie in (0, cells/2 = ", double(c.cells) / 2, ") (close packing at a = L/2)");
  using State = typename Scheme::template state<L, T>;
  using Hook = decltype(std::declval<const State&>().hook());
  using Fluid = lbm::Fluid<L, T, Collision, lbm::AA, Forcing, Hook, Limiter>;
  lbm::Domain<3> d;
  d.size = {c.cells, c.cells, c.cells};
  require(std::abs(double(collision.tau()) - c.tau) < 1e-12,
          "periodic_array_drag: the collision's tau ", double(collision.tau()),
          " differs from the case's ", c.tau);
  Fluid fluid(d, collision);
  fluid.forcing().value = {T(c.body_force), T(0), T(0)};
  State psm(fluid.grid(), {true, true, true});
  const T mid = T(c.cells - 1) / 2;  // between cells: symmetric coverage
  std::vector<Vec<T, 3>> x;
  if (c.centres.empty()) x.push_back(Vec<T, 3>::Constant(mid));
  for (const auto& p : c.centres) x.emplace_back(T(p[0]), T(p[1]), T(p[2]));
  const std::size_t ns = x.size();
  const double period = double(c.cells);
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t j = i + 1; j < ns; ++j) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        double d = double(x[i][a] - x[j][a]);
        d -= period * std::nearbyint(d / period);  // nearest periodic image
        d2 += d * d;
      }
      require(d2 >= 4 * c.radius * c.radius, "periodic_array_drag: spheres ", i, " and ", j,
              " overlap (centre distance ", std::sqrt(d2), " < 2a = ", 2 * c.radius, ")");
    }
  const std::vector<T> r(ns, T(c.radius));
  const std::vector<Vec<T, 3>> v(ns, Vec<T, 3>::Zero());
  const std::vector<dem::Ang<T, 3>> w(ns, dem::Ang<T, 3>::Zero());
  psm.map(x, r, v, w);  // the spheres are fixed: one map for the run
  fluid.hook() = psm.hook();

  ArrayDragResult out;
  const double n_cells = double(c.cells) * double(c.cells) * double(c.cells);
  out.phi = double(ns) * 4.0 / 3.0 * std::numbers::pi * c.radius * c.radius * c.radius / n_cells;
  if constexpr (requires { psm.coverage(); }) {
    for (std::size_t p = 0; p < ns; ++p)
      out.covered_volume += double(psm.coverage().covered_volume(index_t(p)));
  } else {
    out.covered_volume = double(psm.solid_count());
  }
  auto superficial = [&] {
    long double s = 0, m = 0;
    for (const auto& run : fluid.runs())
      for (index_t cell = run.begin; cell < run.end; ++cell) {
        if (detail::solid_node(psm, cell)) continue;  // at rest, its populations unused
        const auto mac = fluid.macro(cell);
        s += mac.u[0];
        m += mac.rho;
      }
    const double fluid_cells = n_cells - detail::solid_count(psm);
    return std::pair{double(s / n_cells), double(m / fluid_cells)};
  };
  double U_prev = 0;
  for (long s = 0; s < c.max_steps; s += c.check_every) {
    // Average over the last two steps: solid operators of the bounce-back kind (MechSys, fully
    // covered cells) leave a period-2 oscillation inside the particle.
    double U = 0;
    for (long k = 0; k < c.check_every; ++k) {
      detail::before_step(psm, fluid);
      fluid.step();
      detail::after_step(psm, fluid);
      if (k >= c.check_every - 2) U += 0.5 * superficial().first;
    }
    out.steps += c.check_every;
    require(std::isfinite(U), "periodic_array_drag: the flow diverged at step ", out.steps);
    if (c.progress) c.progress(out.steps, U);
    const bool steady = U_prev != 0 && std::abs(U - U_prev) < c.steady_tolerance * std::abs(U);
    U_prev = U;
    if (steady) {
      out.converged = true;
      break;
    }
  }
  detail::gather_forces(psm);
  const double rho = superficial().second;
  out.U = U_prev;
  const double mu = rho * (c.tau - 0.5) / 3.0;
  out.K = c.body_force * n_cells / double(ns) / (6 * std::numbers::pi * mu * c.radius * out.U);
  for (std::size_t p = 0; p < ns; ++p)
    out.force_psm += double(psm.force(index_t(p))[0]) / double(ns);
  double fluid_part = 0;
  for (const auto& run : fluid.runs())
    for (index_t cell = run.begin; cell < run.end; ++cell) {
      if constexpr (requires { psm.weight_sum(cell, T(c.tau)); })
        fluid_part += 1.0 - double(psm.weight_sum(cell, T(c.tau)));
      else
        fluid_part += detail::solid_node(psm, cell) ? 0.0 : 1.0;
    }
  out.force_fluid = fluid_part * c.body_force;
  return out;
}
template <lattice::Lattice L, Real T, class Collision, class Scheme>
ArrayDragResult periodic_array_drag(const ArrayDragCase& c) {
  return periodic_array_drag<L, T, Collision, Scheme>(c, Collision(c.tau));
}

/// A sphere of radius a (cells) rotating at Ω (rad per step) about z at the centre of a periodic
/// cube of L cells, fluid at rest far away: the steady torque about z against the unbounded
/// Stokes value −8 π μ a³ Ω. The periodic images change it by O((a/L)³) (the rotlet's velocity
/// decays as r⁻², so images at distance ~L shear the sphere by ~a³Ω/L³).
struct RotatingSphereResult {
  double torque = 0;  ///< z torque from the PSM
  double stokes = 0;  ///< −8 π μ a³ Ω
  double ratio = 0;   ///< torque / stokes
  long steps = 0;
  bool converged = false;
};

template <lattice::Lattice L, Real T, class Collision, class Scheme>
RotatingSphereResult rotating_sphere_torque(index_t cells, double radius, double tau, double omega,
                                            long max_steps = 100000,
                                            double steady_tolerance = 1e-7) {
  static_assert(L::D == 3, "rotating_sphere_torque: a 3D case");
  require(radius > 0 && 2 * radius < double(cells), "rotating_sphere_torque: radius = ", radius,
          " cells must lie in (0, cells/2)");
  using State = typename Scheme::template state<L, T>;
  using Hook = decltype(std::declval<const State&>().hook());
  using Fluid = lbm::Fluid<L, T, Collision, lbm::AA, lbm::NoForce, Hook>;
  lbm::Domain<3> d;
  d.size = {cells, cells, cells};
  Fluid fluid(d, Collision(tau));
  State psm(fluid.grid(), {true, true, true});
  const T mid = T(cells - 1) / 2;
  const std::vector<Vec<T, 3>> x{Vec<T, 3>::Constant(mid)};
  const std::vector<T> r{T(radius)};
  const std::vector<Vec<T, 3>> v{Vec<T, 3>::Zero()};
  const std::vector<dem::Ang<T, 3>> w{dem::Ang<T, 3>(T(0), T(0), T(omega))};
  psm.map(x, r, v, w);
  fluid.hook() = psm.hook();
  RotatingSphereResult out;
  const double mu = (tau - 0.5) / 3;  // rho = 1: the box's mean density stays 1 (mass conserved)
  out.stokes = -8 * std::numbers::pi * mu * radius * radius * radius * omega;
  double prev = 0;
  const long every = 100;
  for (long s = 0; s < max_steps; s += every) {
    double tz = 0;  // mean of the last two steps (see periodic_array_drag)
    for (long k = 0; k < every; ++k) {
      detail::before_step(psm, fluid);
      fluid.step();
      detail::after_step(psm, fluid);
      if (k >= every - 2) {
        detail::gather_forces(psm);
        tz += 0.5 * double(psm.torque(0)[2]);
      }
    }
    out.steps += every;
    require(std::isfinite(tz), "rotating_sphere_torque: the flow diverged at step ", out.steps);
    if (prev != 0 && std::abs(tz - prev) < steady_tolerance * std::abs(tz)) {
      out.converged = true;
      prev = tz;
      break;
    }
    prev = tz;
  }
  out.torque = prev;
  out.ratio = out.torque / out.stokes;
  return out;
}

}  // namespace lbdem::coupling
