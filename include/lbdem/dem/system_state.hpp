#pragma once
// The state of a DEM system, shared by the headers that each do one job on it (drift.hpp,
// force_passes.hpp, wall_contacts.hpp, shadow_correction.hpp, guards.hpp, contact_output.hpp)
// and owned by System (system.hpp), which exposes particles, gravity, fluid_density and
// settings. PassArrays are the raw pointers the force passes work through.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact_history.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/domain.hpp"
#include "lbdem/dem/integrator.hpp"
#include "lbdem/dem/model.hpp"
#include "lbdem/dem/neighbor_list.hpp"
#include "lbdem/dem/pair_table.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/dem/soa_array.hpp"
#include "lbdem/dem/vector_ops.hpp"
#include "lbdem/dem/wall.hpp"

namespace lbdem::dem::detail {

/// One contact's energy defect of a step, to be removed by an impulse along n: the pair's
/// relative kinetic energy is to change by de (shadow_correction.hpp). wall < 0: the pair
/// (i, j); else particle i and wall `wall`.
template <Real T>
struct ShadowEvent {
  index_t i, j;
  int wall;
  T de;
};

template <class M>
struct SystemState {
  using T = typename M::real;
  static constexpr int D = M::dim;
  using Law = typename M::contact_law;
  using Integrator = dem::integrator_of<M>;
  using vec = Vec<T, D>;
  using ang = Ang<T, D>;
  using History = ContactHistories<Law, T, D>;
  static constexpr bool shadow = Integrator::shadow_correction;

  explicit SystemState(const Domain<T, D>& d) : domain_(d) {}

  Particles<T, D> particles;
  vec gravity = vec::Zero();
  T fluid_density = T(0);  ///< buoyancy: gravity acts on (m − ρ_f V)
  Settings<T> settings;

  Domain<T, D> domain_;
  PairTable<Law, T> materials_;
  std::vector<Wall<T, D>> walls_;
  NeighborList<T, D> list_;
  std::array<SoaArray<T>, D> x_ref_;  ///< positions at the last list build
  // per-pair and per-wall-contact state, staggered like the particle arrays
  SoaArray<vec> pair_force_, next_pf_;
  History hist_, next_hist_;
  SoaArray<ang> torque_i_, torque_j_;
  SoaArray<std::uint8_t> touching_, next_touching_;  ///< pair in contact at the last step
  SoaArray<vec> wall_force_;
  History wall_hist_;
  SoaArray<std::uint8_t> wall_touching_;
  std::vector<ShadowEvent<T>> shadow_events_, shadow_carry_;  ///< this step's defects (shadow)
  T skin_ = 0;
  index_t bandwidth_ = 0;  ///< largest j − i of a listed pair (i, j)
  double neighbor_seconds_ = 0;
  T checked_dt_ = -1;
  T time_ = 0;
  long step_ = 0;
  bool ready_ = false;

  [[nodiscard]] T radius(index_t i) const { return particles.radius[std::size_t(i)]; }
  [[nodiscard]] T effective_mass(index_t i) const {
    return particles.mass[std::size_t(i)] - fluid_density * particles.volume(i);
  }
  [[nodiscard]] vec separation(index_t i, index_t j) const {
    vec dx;
    for (int d = 0; d < D; ++d)
      dx[d] = domain_.image(
          particles.x[std::size_t(d)][std::size_t(i)] - particles.x[std::size_t(d)][std::size_t(j)],
          d);
    return dx;
  }
  [[nodiscard]] T overlap(index_t i, index_t j) const {
    return radius(i) + radius(j) - separation(i, j).norm();
  }
  /// The shadow correction adds impulses to both bodies of a pair inside the pass, so it runs
  /// the single-thread pass only.
  [[nodiscard]] bool serial_forces() const {
    if constexpr (shadow) return true;
    return particles.size() < parallel_threshold || thread_count() == 1;
  }
};

/// Pointers of the force passes, copied into each parallel region: a store through the uint8_t
/// contact flags may alias anything, and would otherwise force the compiler to reload every
/// std::vector's data pointer after each flag write.
template <class M>
struct PassArrays {
  using State = SystemState<M>;
  using T = typename State::T;
  static constexpr int D = State::D;
  using History = typename State::History;
  std::array<const T*, D> x;
  std::array<T*, D> v, f;
  std::array<T*, rot_dim<D>> w, t;
  std::array<T, D> period, inv_period;  ///< minimum image; 0 on bounded axes (no branch)
  const T *radius, *mass, *inv_m, *inv_i;
  const int* material;
  const index_t *start, *partner, *tstart, *tpair;
  std::uint8_t* touching;
  Vec<T, D>* pf;
  typename History::tangential_type* ht;
  typename History::rolling_type* hr;
  typename History::twisting_type* hw;
  Ang<T, D>*ti, *tj;
};

/// The force passes' pointers into the state (the state's arrays must not be resized while a
/// pass runs). Always inlined: built in the pass itself, the pointers stay values the compiler
/// can keep in registers; built by a call, they are a struct in memory whose fields are reloaded
/// after every store through the contact flags (measured 5 % slower on bed (a)).
template <class M>
[[gnu::always_inline]] inline PassArrays<M> pass_arrays(SystemState<M>& s) {
  using T = typename SystemState<M>::T;
  constexpr int D = SystemState<M>::D;
  PassArrays<M> a;
  auto& p = s.particles;
  for (int d = 0; d < D; ++d) {
    const auto sd = std::size_t(d);
    a.x[sd] = p.x[sd].data(), a.v[sd] = p.v[sd].data(), a.f[sd] = p.f[sd].data();
    a.period[sd] = s.domain_.periodic[sd] ? s.domain_.length(d) : T(0);
    a.inv_period[sd] = s.domain_.periodic[sd] ? T(1) / s.domain_.length(d) : T(0);
  }
  for (int d = 0; d < rot_dim<D>; ++d)
    a.w[std::size_t(d)] = p.w[std::size_t(d)].data(),
    a.t[std::size_t(d)] = p.t[std::size_t(d)].data();
  a.radius = p.radius.data(), a.mass = p.mass.data();
  a.inv_m = p.inv_mass.data(), a.inv_i = p.inv_inertia.data(), a.material = p.material.data();
  a.start = s.list_.start.data(), a.partner = s.list_.partner.data();
  a.tstart = s.list_.tstart.data(), a.tpair = s.list_.tpair.data();
  a.touching = s.touching_.data(), a.pf = s.pair_force_.data();
  a.ht = s.hist_.tangential.data(), a.hr = s.hist_.rolling.data(), a.hw = s.hist_.twisting.data();
  a.ti = s.torque_i_.data(), a.tj = s.torque_j_.data();
  return a;
}

}  // namespace lbdem::dem::detail
