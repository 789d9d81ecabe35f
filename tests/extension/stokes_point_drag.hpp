#pragma once
// A coupling scheme defined outside lbdem, in one file: one-way point-particle Stokes drag,
//   F = 3π μ d (u_f − v_p),
// u_f the fluid velocity in the cell holding the particle's centre, d the hydrodynamic diameter.
// The fluid feels nothing (NoHook): the limit of particles much smaller than a cell in a dilute
// suspension, where the resolved schemes (PSM, bounce-back) do not apply. It shows the whole
// contract of coupling/scheme.hpp: the slot (couples, name, state, check) and the state's
// constructor, map(), hook(), the optional prepare(Fluid&), force(p) and torque(p).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/coupling/scheme.hpp"
#include "lbdem/lbm/grid.hpp"
#include "lbdem/lbm/hook.hpp"

namespace extension {

template <lbdem::lattice::Lattice L, lbdem::Real T>
class StokesPointDragState {
  static constexpr int D = L::D;
  using Vec = lbdem::Vec<T, D>;
  using Ang = lbdem::dem::Ang<T, D>;

 public:
  StokesPointDragState(const lbdem::lbm::Grid<D>& grid, std::array<bool, D> /*periodic*/)
      : grid_(grid) {}

  void map(std::span<const Vec> centres, std::span<const T> radii, std::span<const Vec> velocities,
           std::span<const Ang> /*omegas*/) {
    centres_.assign(centres.begin(), centres.end());
    radii_.assign(radii.begin(), radii.end());
    velocities_.assign(velocities.begin(), velocities.end());
  }
  [[nodiscard]] lbdem::lbm::NoHook hook() const { return {}; }

  /// Before the fluid step: the drag from the fluid's velocity at each centre (lattice units,
  /// ρ_f = 1 and μ = ν = c_s² (τ − ½)).
  template <class Fluid>
  void prepare(const Fluid& fluid) {
    const T nu = (T(fluid.collision().tau()) - T(0.5)) / T(3);
    force_.assign(centres_.size(), Vec::Zero());
    for (std::size_t p = 0; p < centres_.size(); ++p) {
      std::array<lbdem::index_t, 3> c{0, 0, 0};
      for (int a = 0; a < D; ++a)
        c[std::size_t(a)] = std::clamp<lbdem::index_t>(
            lbdem::index_t(std::lround(double(centres_[p][a]))), 0, grid_.size(a) - 1);
      const auto u = fluid.macro(grid_.cell(c[0], c[1], c[2])).u;
      for (int a = 0; a < D; ++a)
        force_[p][a] = T(3) * std::numbers::pi_v<T> * nu * T(2) * radii_[p] *
                       (T(u[std::size_t(a)]) - velocities_[p][a]);
    }
  }
  [[nodiscard]] const Vec& force(lbdem::index_t p) const {
    return force_[static_cast<std::size_t>(p)];
  }
  [[nodiscard]] const Ang& torque(lbdem::index_t) const { return zero_torque_; }

 private:
  lbdem::lbm::Grid<D> grid_;
  std::vector<Vec> centres_, velocities_, force_;
  std::vector<T> radii_;
  Ang zero_torque_ = Ang::Zero();
};

struct StokesPointDrag {
  static constexpr bool couples = true;
  static constexpr const char* name = "stokes-point-drag";
  template <lbdem::lattice::Lattice L, lbdem::Real T>
  using state = StokesPointDragState<L, T>;
  /// A point particle must be smaller than a cell: refuse resolved particles.
  static void check(const lbdem::coupling::CouplingContext& c) {
    if (!c.free_particles) return;
    lbdem::require(c.min_cells_per_diameter <= 1, "StokesPointDrag: particles span ",
                   c.min_cells_per_diameter,
                   " cells per diameter; a point-particle drag needs at most 1 (use a resolved "
                   "scheme: PSM or bounce-back)");
  }
};

static_assert(lbdem::coupling::CouplingScheme<StokesPointDrag>);
static_assert(lbdem::coupling::CouplingState<StokesPointDragState<lbdem::lattice::D3Q19, double>,
                                             lbdem::lattice::D3Q19, double>);

}  // namespace extension
