#pragma once
// Two-body impact harness (Chung & Ooi 2011 style): a sphere against a sphere or a flat wall,
// started just touching, run until the bodies separate. Used by the tests and examples/impact.
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "lbdem/dem/system.hpp"

namespace lbdem::dem {

template <Real T>
struct ImpactCase {
  Material<T> body1, body2;  ///< body2: the second sphere or the wall
  T r1 = T(0.01), r2 = T(0.01);
  bool wall = false;       ///< body2 is a flat wall (normal +z) instead of a sphere
  std::optional<T> mass2;  ///< explicit mass of sphere 2 (e.g. "effectively infinite")
  Vec<T, 3> v1 = Vec<T, 3>::Zero(), v2 = Vec<T, 3>::Zero();  ///< line of centres is z
  Vec<T, 3> w1 = Vec<T, 3>::Zero(), w2 = Vec<T, 3>::Zero();
  T dt = T(1e-7);
  long max_steps = 10'000'000;
  bool record = false;  ///< keep the time series of overlap and force on body 1
};

template <Real T>
struct ImpactResult {
  T contact_time = 0, max_overlap = 0, peak_force = 0;
  Vec<T, 3> v1, v2, w1, w2;  ///< after separation
  T m1 = 0, m2 = 0, i1 = 0, i2 = 0;
  long steps = 0;
  std::vector<T> t, overlap, force;  ///< time series (if ImpactCase::record)
};

/// Body 1 sits above body 2 (centres on the z axis), touching at z = 0; the bodies' materials
/// are m1 and m2 (flat dem::Material or the law's MaterialOf<Law, T>), c.body1 and c.body2 unused.
template <class Law, Real T, class Material1, class Material2>
ImpactResult<T> run_impact(const ImpactCase<T>& c, const Material1& m1, const Material2& m2) {
  using Sys = System<Model<T, 3, Law>>;
  const T span = 4 * (c.r1 + c.r2) + 1;
  Domain<T, 3> dom;
  dom.lo = Vec<T, 3>::Constant(-span);
  dom.hi = Vec<T, 3>::Constant(span);
  Sys s(dom);
  s.settings.check_interval = 0;
  s.settings.warn_small_step = false;
  const int a = s.add_material(m1);
  const int b = s.add_material(m2);
  s.add_particle(Vec<T, 3>(0, 0, c.r1), c.v1, c.r1, a);
  s.particles.set_omega(0, c.w1);
  if (c.wall) {
    Wall<T, 3> w;
    w.point = Vec<T, 3>::Zero();
    w.normal = Vec<T, 3>::UnitZ();
    w.material = b;
    s.add_wall(w);
  } else {
    if (c.mass2)
      s.add_particle(Vec<T, 3>(0, 0, -c.r2), c.v2, c.r2, b, *c.mass2);
    else
      s.add_particle(Vec<T, 3>(0, 0, -c.r2), c.v2, c.r2, b);
    s.particles.set_omega(1, c.w2);
  }
  ImpactResult<T> r;
  bool touched = false;
  long in_contact = 0;
  for (long k = 0; k < c.max_steps; ++k) {
    s.step(c.dt);
    const T gap = c.wall ? s.particles.position(0)[2] - c.r1
                         : (s.particles.position(0) - s.particles.position(1)).norm() - c.r1 - c.r2;
    const T force = s.particles.force(0).norm();
    if (c.record && (gap < 0 || touched)) {
      r.t.push_back(s.time()), r.overlap.push_back(std::max(-gap, T(0)));
      r.force.push_back(force);
    }
    if (gap < 0) {
      touched = true;
      ++in_contact;
      r.max_overlap = std::max(r.max_overlap, -gap);
      r.peak_force = std::max(r.peak_force, force);
    } else if (touched) {
      r.steps = k + 1;
      break;
    }
  }
  require(touched && r.steps > 0, "run_impact: the bodies did not separate within ", c.max_steps,
          " steps");
  r.contact_time = T(in_contact) * c.dt;
  r.v1 = s.particles.velocity(0), r.w1 = s.particles.omega(0);
  r.m1 = s.particles.mass[0], r.i1 = s.particles.inertia[0];
  if (!c.wall) {
    r.v2 = s.particles.velocity(1), r.w2 = s.particles.omega(1);
    r.m2 = s.particles.mass[1], r.i2 = s.particles.inertia[1];
  } else {
    r.v2 = r.w2 = Vec<T, 3>::Zero();
    r.m2 = r.i2 = std::numeric_limits<T>::infinity();
  }
  return r;
}

/// The same with the case's flat materials c.body1 and c.body2.
template <class Law, Real T>
ImpactResult<T> run_impact(const ImpactCase<T>& c) {
  return run_impact<Law>(c, c.body1, c.body2);
}

}  // namespace lbdem::dem
