#pragma once
// The kick–drift half of a velocity-Verlet step on the particle arrays, and the skin test that
// decides whether the drift needs a neighbour-list rebuild. The loops stream the SoA arrays
// through hoisted raw pointers under `omp simd` (vectorized, no run-time alias checks); above
// parallel_threshold particles they run in 1024-particle blocks on the OpenMP threads.
#include <algorithm>
#include <array>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/dem/system_state.hpp"
#include "lbdem/dem/vector_ops.hpp"

namespace lbdem::dem::detail {

template <class M>
struct Drift {
  using State = SystemState<M>;
  using T = typename State::T;
  static constexpr int D = State::D;
  using vec = typename State::vec;

  /// Whether the drift x + Δt (v + h F/m) takes a particle more than skin/2 away from its
  /// position at the last list build.
  [[nodiscard]] static bool moves_beyond_skin(const State& s, T h, T dt) {
    const index_t n = s.particles.size();
    const T lim = T(0.25) * s.skin_ * s.skin_;
    if (n < parallel_threshold || s.serial_forces()) return max_drift_sq(s, h, dt, 0, n) > lim;
    constexpr index_t block = 1024;
    const index_t nb = (n + block - 1) / block;
    T r2max = 0;
#pragma omp parallel for schedule(static) reduction(max : r2max)
    for (index_t k = 0; k < nb; ++k)
      r2max = std::max(r2max, max_drift_sq(s, h, dt, k * block, std::min(n, (k + 1) * block)));
    return r2max > lim;
  }
  /// Largest squared distance from the list-build position after the drift, over [b, e)
  /// (a plain `omp simd` loop: it vectorizes, unlike a combined `parallel for simd`).
  [[nodiscard]] static T max_drift_sq(const State& s, T h, T dt, index_t b, index_t e) {
    const auto& p = s.particles;
    std::array<const T*, D> X, V, F, X0;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      X[sd] = p.x[sd].data(), V[sd] = p.v[sd].data(), F[sd] = p.f[sd].data();
      X0[sd] = s.x_ref_[sd].data();
    }
    const T* inv_m = p.inv_mass.data();
    T r2max = 0;
    LBDEM_DEM_SIMD(reduction(max : r2max))
    for (index_t i = b; i < e; ++i) {
      const T hm = h * inv_m[i];
      T r2 = 0;
      for (int d = 0; d < D; ++d) {
        const auto sd = std::size_t(d);
        const T x = X[sd][i] + dt * (V[sd][i] + hm * F[sd][i]);
        r2 += (x - X0[sd][i]) * (x - X0[sd][i]);
      }
      r2max = std::max(r2max, r2);
    }
    return r2max;
  }

  /// For particles [b, e): v += h F/m, ω += h M/I, x += Δt v; then F = (m − ρ_f V) g + f_ext,
  /// M = t_ext, the start of the next force sum.
  /// Returns the largest squared distance from the list-build positions after the drift.
  static T kick_drift(State& s, T h, T dt, index_t b, index_t e) {
    if (e - b < parallel_threshold || s.serial_forces())
      return kick_drift_block<true>(s, h, dt, b, e);
    constexpr index_t block = 1024;
    const index_t nb = (e - b + block - 1) / block;
    T r2max = 0;
#pragma omp parallel for schedule(static) reduction(max : r2max)
    for (index_t k = 0; k < nb; ++k)
      r2max = std::max(
          r2max, kick_drift_block<true>(s, h, dt, b + k * block, std::min(e, b + (k + 1) * block)));
    return r2max;
  }
  template <bool Measure>
  static T kick_drift_block(State& s, T h, T dt, index_t b, index_t e) {
    if (s.fluid_density == T(0)) return kick_drift<false, Measure>(s, h, dt, b, e);
    return kick_drift<true, Measure>(s, h, dt, b, e);
  }
  /// With `Measure`, also returns the largest squared distance from the list-build positions.
  template <bool Buoyant, bool Measure>
  static T kick_drift(State& s, T h, T dt, index_t b, index_t e) {
    auto& p = s.particles;
    // Hoisted raw pointers: `omp simd` tells the compiler the arrays do not overlap, so the
    // loop vectorizes without run-time alias checks over its many streams.
    std::array<T*, D> X, V, F;
    std::array<const T*, D> Fe, X0;
    std::array<T*, rot_dim<D>> W, Tq;
    std::array<const T*, rot_dim<D>> Te;
    for (int d = 0; d < D; ++d) {
      const auto sd = std::size_t(d);
      X[sd] = p.x[sd].data(), V[sd] = p.v[sd].data(), F[sd] = p.f[sd].data();
      Fe[sd] = p.f_ext[sd].data(), X0[sd] = s.x_ref_[sd].data();
    }
    for (int d = 0; d < rot_dim<D>; ++d) {
      const auto sd = std::size_t(d);
      W[sd] = p.w[sd].data(), Tq[sd] = p.t[sd].data(), Te[sd] = p.t_ext[sd].data();
    }
    const T* inv_m = p.inv_mass.data();
    const T* inv_i = p.inv_inertia.data();
    const T* mass = p.mass.data();
    const T* R = p.radius.data();
    const vec g = s.gravity;
    const T rho_f = s.fluid_density;
    T r2max = 0;
    LBDEM_DEM_SIMD(reduction(max : r2max))
    for (index_t i = b; i < e; ++i) {
      const T hm = h * inv_m[i], hi = h * inv_i[i];
      T m_eff = mass[i];
      if constexpr (Buoyant) m_eff -= rho_f * body_volume<D>(R[i]);
      T r2 = 0;
      for (int d = 0; d < D; ++d) {
        const auto sd = std::size_t(d);
        const T v = V[sd][i] + hm * F[sd][i];
        V[sd][i] = v;
        const T x = X[sd][i] + dt * v;
        X[sd][i] = x;
        if constexpr (Measure) r2 += (x - X0[sd][i]) * (x - X0[sd][i]);
        F[sd][i] = m_eff * g[d] + Fe[sd][i];
      }
      for (int d = 0; d < rot_dim<D>; ++d) {
        const auto sd = std::size_t(d);
        W[sd][i] += hi * Tq[sd][i];
        Tq[sd][i] = Te[sd][i];
      }
      r2max = std::max(r2max, r2);
    }
    return r2max;
  }

  /// F = (m − ρ_f V) g + f_ext, M = t_ext (before the first force sum).
  static void reset_forces(State& s) {
    auto& p = s.particles;
    for (index_t i = 0; i < p.size(); ++i) {
      const auto si = std::size_t(i);
      T m_eff = p.mass[si];
      if (s.fluid_density != T(0)) m_eff -= s.fluid_density * body_volume<D>(p.radius[si]);
      for (int d = 0; d < D; ++d)
        p.f[std::size_t(d)][si] = m_eff * s.gravity[d] + p.f_ext[std::size_t(d)][si];
      for (int d = 0; d < rot_dim<D>; ++d) p.t[std::size_t(d)][si] = p.t_ext[std::size_t(d)][si];
    }
  }
};

}  // namespace lbdem::dem::detail
