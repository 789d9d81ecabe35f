#pragma once
// A sphere settling (ρ_s > ρ_f) or rising (ρ_s < ρ_f) in a periodic cube: the moving-particle
// form of the simple cubic array of Zick & Homsy 1982 (J. Fluid Mech. 115:13). The full coupled
// Solver in lattice units (Δx = Δt = ρ_f = 1), buoyancy mode. The DEM's periodic neighbour list
// needs a period above two diameters, so φ < π/48 ≈ 0.065 (Zick & Homsy's φ = 0.064 fits).
//
// The particle feels its buoyant weight W' = (ρ_s − ρ_f) V g; a uniform body force on the fluid,
// −W' / (ρ_f (L³ − V)), holds the total momentum still (the periodic counterpart of the floor).
// At steady state the sphere moves at v_p relative to the fluid and the relative superficial
// velocity U = ⟨u − v_p⟩ over all cells (≈ 0 inside the sphere) gives
//     K = F_ZH / (6 π μ a U),   F_ZH = |W'| / (1 − φ),
// the drag coefficient of the fixed array (F_ZH = −∇p L³, the drag plus the mean gradient's
// "buoyancy" on V, as in coupling/periodic_array.hpp). K does not depend on ρ_s/ρ_f: a scan over
// the density ratio at fixed W' must give one K wherever the coupling is stable.
//
// At ρ_s/ρ_f = 1 there is no weight; the sphere starts at the target speed instead and must
// slow down (K is not defined; `decay` is |v_p(end)| / |v_p(0)|).
//
// The drive reaches the fluid as Σ (1 − Σ B) b, not (L³ − V) b: with B = ε (Σ ε = V to < 0.3
// cells) the balance holds to ~1e-3 of W'; with WeightTau (Σ B < V) the whole box drifts slowly,
// which shifts K by up to ~1 % at large ρ_s/ρ_f (the particle's m A). `drift` reports it.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/lattice/d3q19.hpp"
#include "lbdem/lbm/streaming.hpp"
#include "lbdem/solver/model.hpp"
#include "lbdem/solver/solver.hpp"

namespace lbdem::solver {

struct PeriodicSettlingCase {
  index_t cells = 16;          ///< period L (cells)
  double radius = 3.9704;      ///< a (cells); 2a = 0.4963 L at L = 16: φ = 0.064 (K = 2.81)
  double tau = 1.0;            ///< relaxation time
  double density_ratio = 2.0;  ///< ρ_s/ρ_f
  double target_speed = 2e-3;  ///< expected U (sets W' from the dilute-array drag estimate)
  long steps = 3000;           ///< LBM steps
  long average_over = 200;     ///< K, U, v_p: means over the last steps (even: period-2 modes)
  double added_mass_coefficient = 0;  ///< solver::Settings::added_mass_coefficient
  double min_density_ratio = -1;      ///< < 0: the solver's default guards; else both limits
  double max_speed = 0.2;             ///< |v_p| above this (lattice) counts as diverged
  std::function<void(long, double, double)> progress;  ///< (step, v_p along W', U) every 100 steps
};

struct PeriodicSettlingResult {
  bool stable = false;
  std::string failure;    ///< why not (diverged, refused by the guard, stopped by a monitor)
  long steps = 0;         ///< steps done
  double phi = 0;         ///< 4/3 π a³ / L³
  double weight = 0;      ///< |W'| (lattice force)
  double K = 0;           ///< F_ZH / (6 π μ a U); 0 at ρ_s/ρ_f = 1
  double U = 0;           ///< relative superficial velocity along W'
  double v_particle = 0;  ///< particle velocity along W'
  double change = 0;      ///< |K(end) − K(end − average_over)| / K: how steady
  double drift = 0;       ///< mean fluid + particle momentum velocity at the end / U
  double decay = 0;       ///< ρ_s/ρ_f = 1: |v_p(end)| / |v_p(0)|
  double max_speed = 0;   ///< largest |v_p| seen
};

/// Sangani & Acrivos (1982) dilute series for the simple cubic array (used only to size W').
inline double dilute_array_drag(double phi) {
  return 1 / (1 - 1.7601 * std::cbrt(phi) + phi - 1.5593 * phi * phi);
}

template <class Collision, class Scheme, Real T = double>
PeriodicSettlingResult periodic_settling(const PeriodicSettlingCase& c) {
  using L = lattice::D3Q19;
  using M = Model<T, L, Collision, lbm::AA, dem::PaperLaw, Scheme>;
  require(c.cells >= 4, "periodic_settling: cells = ", c.cells, " must be >= 4");
  require(c.radius > 0 && 4 * c.radius < double(c.cells), "periodic_settling: radius = ", c.radius,
          " cells must lie in (0, cells/4 = ", double(c.cells) / 4,
          ") (the DEM's periodic neighbour list needs a period above two diameters; φ < 0.065)");
  require(c.tau > 0.5 && std::isfinite(c.tau), "periodic_settling: tau = ", c.tau,
          " must be > 0.5");
  require(c.density_ratio > 0 && std::isfinite(c.density_ratio),
          "periodic_settling: density ratio = ", c.density_ratio, " must be finite and > 0");
  require(c.target_speed > 0 && c.target_speed < 0.1,
          "periodic_settling: target speed = ", c.target_speed,
          " must lie in (0, 0.1) (lattice units)");
  require(c.steps > 0 && c.average_over >= 2 && c.average_over <= c.steps,
          "periodic_settling: need steps > 0 and 2 <= average_over <= steps");

  const double n = double(c.cells), n3 = n * n * n;
  const double V = 4.0 / 3.0 * std::numbers::pi * c.radius * c.radius * c.radius;
  const double mu = (c.tau - 0.5) / 3;  // ρ_f ν, ρ_f = 1
  PeriodicSettlingResult out;
  out.phi = V / n3;
  const double r = c.density_ratio;
  const bool neutral = r == 1;
  const double sgn = r >= 1 ? 1.0 : -1.0;  // +1: W' points along −z
  out.weight = neutral ? 0.0
                       : (1 - out.phi) * 6 * std::numbers::pi * mu * c.radius *
                             dilute_array_drag(out.phi) * c.target_speed;
  const double g = neutral ? 0.0 : out.weight / (std::abs(r - 1) * V);

  dem::Domain<T, 3> box;
  box.lo = Vec<T, 3>::Zero();
  box.hi = Vec<T, 3>::Constant(T(n));
  box.periodic = {true, true, true};
  lbm::Domain<3> fd;
  fd.size = {c.cells, c.cells, c.cells};
  Solver<M> s(box, fd, {1.0, 1.0, 1.0}, Collision(T(c.tau)));
  dem::Material<T> mat;
  mat.density = T(r);
  mat.stiffness = T(1e-9);  // a lone sphere: no contacts; keeps the DEM step check quiet
  const int m = s.dem().add_material(mat);
  s.dem().settings.skin = T(std::min(0.2 * c.radius, 0.45 * (n - 4 * c.radius)));
  const Vec<T, 3> v0(0, 0, T(neutral ? -c.target_speed : 0.0));
  s.dem().add_particle(Vec<T, 3>::Constant(T(n / 2)), v0, T(c.radius), m);
  s.gravity = Vec<T, 3>(0, 0, T(-g));
  // −W' / (ρ_f (L³ − V)) on the fluid: W' = (ρ_s − ρ_f) V g.
  s.fluid_acceleration = Vec<T, 3>(0, 0, T((r - 1) * V * g / (n3 - V)));
  s.settings.dem_substeps = 1;
  s.settings.added_mass_coefficient = c.added_mass_coefficient;
  if (c.min_density_ratio >= 0)
    s.settings.min_density_ratio = s.settings.min_density_ratio_added_mass = c.min_density_ratio;

  const auto& P = s.dem().particles;
  auto fluid_mean_uz = [&] {
    long double sum = 0;
    for (const auto& run : s.fluid().runs())
      for (index_t cell = run.begin; cell < run.end; ++cell) sum += s.fluid().macro(cell).u[2];
    return double(sum / n3);
  };
  auto drag = [&](double U) {
    return out.weight / (1 - out.phi) / (6 * std::numbers::pi * mu * c.radius * U);
  };
  double U_sum = 0, v_sum = 0, K_prev = 0;
  try {
    s.initialize();
    for (long k = 0; k < c.steps; ++k) {
      s.step();
      out.steps = k + 1;
      const double vz = double(P.v[2][0]);
      out.max_speed = std::max(out.max_speed, std::abs(vz));
      if (!std::isfinite(vz) || std::abs(vz) > c.max_speed) {
        out.failure = message("diverged: particle speed ", std::abs(vz), " above ", c.max_speed,
                              " at step ", k + 1);
        return out;
      }
      const bool last = k >= c.steps - c.average_over;
      const bool before = k >= c.steps - 2 * c.average_over && !last;
      if (last || before || (c.progress && (k + 1) % 100 == 0)) {
        const double U = sgn * (fluid_mean_uz() - vz);
        if (c.progress && (k + 1) % 100 == 0) c.progress(k + 1, -sgn * vz, U);
        if (before) K_prev += U / double(c.average_over);
        if (last) U_sum += U, v_sum += -sgn * vz;
      }
    }
  } catch (const StabilityError& e) {
    out.failure = e.what();
    return out;
  } catch (const InputError& e) {
    out.failure = e.what();
    return out;
  }
  out.stable = true;
  out.U = U_sum / double(c.average_over);
  out.v_particle = v_sum / double(c.average_over);
  // Mean velocity of all the mass (fluid everywhere + the particle's excess) relative to U.
  const double p = fluid_mean_uz() * n3 + (r - 1) * V * double(P.v[2][0]);
  out.drift = std::abs(p / (n3 + (r - 1) * V)) / std::abs(out.U);
  if (neutral) {
    out.decay = std::abs(double(P.v[2][0])) / c.target_speed;
  } else {
    out.K = drag(out.U);
    out.change = std::abs(out.K - drag(K_prev)) / out.K;
  }
  return out;
}

}  // namespace lbdem::solver
