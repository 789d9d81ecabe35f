#pragma once
// The elastic frictionless gas of the energy validation (total energy to 1e-6 over 10³ collisions
// per particle at Δt = t_c/50), used by tests/dem (through tests/support/elastic_gas_energy.hpp)
// and by the examples/elastic_gas driver. Periodic box, unit diameter and mass, velocities
// uniform in (−1, 1)^D: 32 disks at area fraction 0.4 (2D) or 64 spheres at volume fraction 0.3
// (3D). Δt = t_c / steps_per_tc, with t_c the Hooke contact time or, for Hertz, the contact time
// at unit approach speed, 2.868 (m*² / (R* E*² v))^{1/5}.
#include <algorithm>
#include <cmath>
#include <random>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/integrator.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/dem/system.hpp"

namespace lbdem::dem {

/// Runs the gas for `collisions` per particle (a collision occupies steps_per_tc steps of one
/// pair, two particles) and calls probe(collisions_so_far, |E − E0|/E0) at every contact-free
/// instant (where the kinetic energy is the whole energy). Returns the largest error seen.
template <class Integrator = VelocityVerlet, int D = 2, class Normal = Hooke, class Probe>
double elastic_gas_energy(double steps_per_tc, double collisions, Probe&& probe) {
  using V = Vec<double, D>;
  using elastic = ContactLaw<Normal, NoDamping, NoTangential, NoRolling>;
  require(steps_per_tc > 0 && collisions > 0, "elastic gas: steps_per_tc = ", steps_per_tc,
          " and collisions = ", collisions, " must be > 0");
  const int n = D == 2 ? 32 : 64, side = D == 2 ? 6 : 4;
  const double unit_volume = body_volume<D>(0.5);
  const double L = D == 2 ? std::sqrt(n * unit_volume / 0.4) : std::cbrt(n * unit_volume / 0.3);
  Domain<double, D> d;
  d.lo = V::Zero(), d.hi = V::Constant(L);
  for (auto& p : d.periodic) p = true;
  System<Model<double, D, elastic, Integrator>> s(d);
  Material<double> m;
  m.stiffness = 1e4, m.youngs_modulus = 1e6, m.density = 1 / unit_volume, m.restitution = 1;
  const int id = s.add_material(m);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = L / side;
  for (int k = 0; k < n; ++k) {
    V x, v;
    for (int c = 0, q = k; c < D; ++c, q /= side) x[c] = (q % side + 0.5) * a;
    // 2D: y drawn before x, the order g++ evaluated the original V(u(rng), u(rng)) in (the
    // order of a constructor's arguments is unspecified), so the recorded numbers stand and
    // every compiler runs the same gas.
    if constexpr (D == 2) {
      const double vy = u(rng);
      v = V(u(rng), vy);
    } else {
      for (int c = 0; c < D; ++c) v[c] = u(rng);
    }
    s.add_particle(x, v, 0.5, id);
  }
  s.settings.warn_small_step = false;
  s.initialize();
  double tc = s.step_limits().contact_time;
  if constexpr (Normal::exponent != 1) {  // Hertz: the contact time at unit speed
    const double e_star = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
    const double m_eff = 0.5, r_eff = 0.25;
    tc = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star), 0.2);
  }
  const double dt = tc / steps_per_tc;
  const double e0 = s.kinetic_energy();
  double err = 0, contact_steps = 0;
  const auto done = [&] { return contact_steps / steps_per_tc * 2 / n; };
  while (done() < collisions) {
    s.step(dt);
    const auto c = s.contact_count();
    contact_steps += double(c);
    if (c == 0) {
      const double e = std::abs(s.kinetic_energy() - e0) / e0;
      err = std::max(err, e);
      probe(done(), e);
    }
  }
  return err;
}

}  // namespace lbdem::dem
