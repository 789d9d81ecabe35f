#pragma once
// The paper's configuration (Ge, Man, Hill, Wang & Galindo-Torres 2024, arXiv 2408.13730, whose
// simulations ran MechSys; Galindo-Torres 2013, CMAME 265:107) as one model, every piece a slot:
//   collision    BGK inside MechSys's Smagorinsky closure (Sc = 0.17 unless given)
//   forcing      the velocity shift u_eq = u + τ₀ F/ρ (no source term)
//   limiter      the α limiter in every fluid cell (lbm::PopulationLimiter)
//   coupling     PaperPsm: edge-length coverage γ, B = γ(τ₀−½)/((1−γ)+(τ₀−½)) from the base τ₀,
//                the MechSys solid operator, one particle per cell (the larger γ wins); the
//                particle force from the unscaled B Ω^s
//   step order   u_s from the previous step, one DEM step per LBM step, position-Verlet kick
//   contact law  Hookean spring-dashpot with Coulomb friction (dem::PaperLaw)
// A user switches one piece off by deriving and renaming that slot, e.g.
//   struct NoLimiter : solver::PaperModel<double, lattice::D3Q19> { using limiter = lbm::NoLimiter;
//   };
// (the coupling then refuses moving particles: docs/guide-coupling.md, "The paper's coupling").
#include "lbdem/coupling/psm_coupling.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lbm/collision/bgk.hpp"
#include "lbdem/lbm/collision/smagorinsky.hpp"
#include "lbdem/lbm/forcing.hpp"
#include "lbdem/lbm/limiter.hpp"
#include "lbdem/lbm/streaming.hpp"
#include "lbdem/solver/step_order.hpp"

namespace lbdem::solver {

template <Real T, lattice::Lattice L>
struct PaperModel {
  using real = T;
  using lattice = L;
  using collision = lbm::Smagorinsky<lbm::BGK<L, T>, lbm::smagorinsky::MechSys>;
  using streaming = lbm::AA;
  using forcing = lbm::VelocityShiftForce<T, L::D>;
  using limiter = lbm::PopulationLimiter;
  using contact_law = dem::PaperLaw;
  using coupling = coupling::PaperPsm;
  using step_order = MechSysStepOrder;
  static constexpr int dim = L::D;
  /// The collision operator of the model at base relaxation time tau (Sc: MechSys's constant).
  static collision make_collision(double tau,
                                  double sc = lbm::smagorinsky::MechSys::default_constant) {
    return collision(lbm::BGK<L, T>(tau), sc);
  }
};

}  // namespace lbdem::solver
