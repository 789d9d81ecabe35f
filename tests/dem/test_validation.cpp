// Long validations (ctest -L validation). Fast CI-sized variants live in the other test files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "../support/elastic_gas_energy.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/scenes/column_collapse.hpp"

namespace dem = lbdem::dem;
using V2 = lbdem::Vec<double, 2>;
using lbdem::index_t;

namespace {
using lbdem_dem_test::gas_energy_error;

// Least-squares slope of log y on log x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}
}  // namespace

// Elastic frictionless gas, 1e3 collisions per particle: the energy error at contact-free
// instants falls as Δt² (docs/validation-dem.md has the table and the reason it cannot reach 1e-6
// at t_c/50 with velocity Verlet).
TEST(DemValidation, ElasticGasEnergyConvergesSecondOrder) {
  const double e50 = gas_energy_error(50, 1000), e100 = gas_energy_error(100, 1000),
               e200 = gas_energy_error(200, 1000);
  std::printf(
      "energy error over 1e3 collisions/particle: t_c/50 %.3e, t_c/100 %.3e, t_c/200 %.3e\n", e50,
      e100, e200);
  EXPECT_LT(e50, 5e-3);
  EXPECT_GT(std::log2(e50 / e200) / 2, 1.6);  // observed order over a factor 4 in Δt
}

// The issue's energy target: an elastic frictionless gas keeps its total energy to 1e-6 over 1e3
// collisions per particle at Δt = t_c/50. Met with dem::ShadowCorrectedVerlet (velocity Verlet
// plus the impulse that removes each contact step's shadow-energy defect, integrator.hpp;
// derivation in scripts/dem/verlet_contact_onset.py): measured 1.2e-12 (t_c/50) and 2.4e-12
// (t_c/100), i.e. round-off. Correcting the onset and exit steps only (ShadowOnsetVerlet) leaves
// the multi-body remainder, 2e-5 at t_c/50, printed for docs/validation-dem.md.
TEST(DemValidation, ElasticGasShadowCorrectedMeetsIssueTarget) {
  const double e50 = gas_energy_error<dem::ShadowCorrectedVerlet>(50, 1000),
               e100 = gas_energy_error<dem::ShadowCorrectedVerlet>(100, 1000);
  const double o50 = gas_energy_error<dem::ShadowOnsetVerlet>(50, 1000),
               o100 = gas_energy_error<dem::ShadowOnsetVerlet>(100, 1000);
  std::printf(
      "energy error over 1e3 collisions/particle, shadow-corrected: t_c/50 %.3e, t_c/100 %.3e; "
      "onset/exit only: t_c/50 %.3e, t_c/100 %.3e\n",
      e50, e100, o50, o100);
  EXPECT_LT(e50, 1e-6);
  EXPECT_LT(e100, 1e-6);
}

// The same in 3D (64 spheres, volume fraction 0.3, 300 collisions per particle at t_c/50), Hooke
// and Hertz (Δt from the Hertz contact time at unit approach speed): round-off, measured
// 2.7e-13 and 6.2e-13 (plain velocity Verlet 1.0e-3 and 1.1e-4); tolerance 1e-10.
TEST(DemValidation, ElasticGas3DShadowCorrectedIsExact) {
  const double hooke = gas_energy_error<dem::ShadowCorrectedVerlet, 3>(50, 300);
  const double hertz = gas_energy_error<dem::ShadowCorrectedVerlet, 3, dem::Hertz>(50, 300);
  const double plain_hooke = gas_energy_error<dem::VelocityVerlet, 3>(50, 300);
  const double plain_hertz = gas_energy_error<dem::VelocityVerlet, 3, dem::Hertz>(50, 300);
  std::printf(
      "3D gas, 300 collisions/particle at t_c/50: Hooke plain %.3e, corrected %.3e; Hertz plain "
      "%.3e, corrected %.3e\n",
      plain_hooke, hooke, plain_hertz, hertz);
  EXPECT_LT(hooke, 1e-10);
  EXPECT_LT(hertz, 1e-10);
  EXPECT_GT(plain_hooke, 1e-5);  // the scene collides enough to show the plain error
  EXPECT_GT(plain_hertz, 1e-6);
}

// Run-outs r = (L_f − L_i)/L_i of the dry collapse scene (μ = 0.5, SDS μ_r = 0.1, L_i = 10 d)
// at each A, the scene set up further by `setup`.
template <int D, class Setup>
std::vector<double> collapse_runouts(const std::vector<double>& as, Setup&& setup) {
  std::vector<double> rs;
  for (const double a : as) {
    dem::ColumnCollapse<double> c;
    c.column_length = 0.03, c.aspect_ratio = a, c.tank_length = 0.45;
    c.friction = 0.5, c.rolling_friction = 0.1;
    setup(c);
    using law =
        dem::ContactLaw<dem::Hooke, dem::RestitutionDamping, dem::LinearHistory, dem::SDSRolling>;
    dem::System<dem::Model<double, D, law>> s(dem::collapse_domain<double, D>(c));
    s.settings.warn_small_step = false;
    const auto w = dem::build_column(s, c);
    dem::open_gate(s, w, c);
    const double dt = s.step_limits().contact_time / c.steps_per_contact;
    dem::run_until_deposited(s, c, dt, 10.0, 1.0, [](double) {});
    const double front = dem::front_and_height(s, c).first;
    rs.push_back((front - c.column_length) / c.column_length);
    std::printf("A = %.2f (seed %u): run-out %.3f (r/A = %.3f)\n", a, c.seed, rs.back(),
                rs.back() / a);
  }
  return rs;
}

// The published band for quasi-2D dry collapses (tests/data/column_collapse_scaling.csv):
//  - exponent in (2/3 − 0.05, 1 + 0.1): r ∝ A below A ≈ 1.8-3 and A^{2/3} above (Lube et al. 2005,
//    Lajeunesse et al. 2005), 0.9 ± 0.1 in wide channels (Balmforth & Kerswell 2005). The laws
//    r = 1.2 A and 1.9 A^{2/3} (Lube et al. 2005, Lajeunesse et al. 2005), fitted as one power
//    over A = 0.5-4 like a model's run-outs, give 1.00-1.04 (A = 2 and 3 read off either branch);
//  - r/A in (1, 2.1) at each A: the laws' prefactors are 1.2 and 1.9 (r/A = 1.2-1.5 over these
//    A); the bounds lie below the smaller and 10 % above the larger.
void expect_in_band(const std::vector<double>& as, const std::vector<double>& rs) {
  const double slope = loglog_slope(as, rs);
  std::printf("run-out exponent %.3f\n", slope);
  EXPECT_GT(slope, 2.0 / 3.0 - 0.05);
  EXPECT_LT(slope, 1.0 + 0.1);
  for (std::size_t i = 0; i < as.size(); ++i) {
    EXPECT_GT(rs[i] / as[i], 1.0) << as[i];
    EXPECT_LT(rs[i] / as[i], 2.1) << as[i];
  }
}

template <int D, class Setup>
void expect_runout_in_band(const std::vector<double>& as, Setup&& setup) {
  expect_in_band(as, collapse_runouts<D>(as, setup));
}

// Dry 2D column collapse (polydisperse disks, μ = 0.5, SDS μ_r = 0.1, L_i = 10 d, flat floor) at
// aspect ratios 0.5-4: the 2D model's own expectation, not the published band. A layer of disks
// has neither a third dimension nor side walls, and its large columns stay too mobile to bend
// over to A^{2/3}, so the exponent lies above the band's 1.1 for every variant tried
// (docs/validation-dem.md, "2D disks"). Measured over fills 1-6 (mean run-outs 0.45, 1.28, 3.27,
// 4.90, 6.63): exponent 1.294; single fills scatter 1.12-1.61 (mostly A = 0.5, five grains high),
// four-fill means 1.27-1.35. Tolerances: ±0.1 on the exponent (about three times the scatter of
// a six-fill mean) and ±10 % on the mean run-outs at A = 2-4, which scatter by under 3 %
// between four-fill means. A regression of the contact law, the integrator or the scene that
// moves them further fails, as does a 2D model whose exponent falls into the band (< 1.194).
TEST(DemValidation, ColumnCollapseRunOut2DDisks) {
  const std::vector<double> as{0.5, 1, 2, 3, 4};
  constexpr int fills = 6;
  std::vector<double> mean(as.size(), 0.0);
  for (unsigned seed = 1; seed <= fills; ++seed) {
    const auto rs =
        collapse_runouts<2>(as, [seed](dem::ColumnCollapse<double>& c) { c.seed = seed; });
    std::printf("seed %u: exponent %.3f\n", seed, loglog_slope(as, rs));
    for (std::size_t i = 0; i < as.size(); ++i) mean[i] += rs[i] / fills;
  }
  const double slope = loglog_slope(as, mean);
  std::printf("mean run-outs %.3f %.3f %.3f %.3f %.3f: exponent %.3f\n", mean[0], mean[1], mean[2],
              mean[3], mean[4], slope);
  EXPECT_NEAR(slope, 1.294, 0.1);
  const double expected[] = {3.275, 4.901, 6.630};  // A = 2, 3, 4
  for (std::size_t i = 2; i < as.size(); ++i)
    EXPECT_NEAR(mean[i] / expected[i - 2], 1.0, 0.1) << "A = " << as[i];
}

// The same collapse as a quasi-2D channel, the experiments' geometry: 3D spheres between
// frictional side walls (μ_wall = μ) 7.9 d apart (slab_width 8 rounds to 7 fill spacings) on a
// rough base of fixed grains. Lube et al. 2005 and Lajeunesse et al. 2005 collapse in channels
// with walls; side-wall friction lowers the exponent (Balmforth & Kerswell 2005: 0.9 ± 0.1 in
// wide channels, 0.65 in narrow slots). The published band (expect_in_band). Measured
// (docs/validation-dem.md): exponent 1.02-1.04 over three realisations, r/A = 1.11-1.29; the
// exponent rises with W (4.5 d: 0.89; periodic: 1.15), so the channel's width is part of the
// set-up. About 17 min on one core.
TEST(DemValidation, ColumnCollapseRunOutScalingChannel3D) {
  expect_runout_in_band<3>({0.5, 1, 2, 3, 4}, [](dem::ColumnCollapse<double>& c) {
    c.tank_length = 0.3, c.slab_width = 8, c.side_walls = true, c.rough_base = true;
  });
}

// The thin periodic slab the issue names: 3D spheres in a slab 7.9 d wide, periodic across y (no
// side walls), on a rough base of fixed grains; the same band. A single realisation's exponent
// scatters by about ±0.02 at this width (docs/validation-dem.md: 1.075 and 1.099 from the
// driver), so the test fits the mean run-out of two fills (seeds 1 and 2) at each A, as the
// experiments average repeated runs. The exponent rises as the slab narrows (4.5 d: 1.15), so
// the width is part of the set-up. About 25 min on one core.
TEST(DemValidation, ColumnCollapseRunOutScalingPeriodicSlab3D) {
  const std::vector<double> as{0.5, 1, 2, 3, 4};
  std::vector<double> mean(as.size(), 0.0);
  for (const unsigned seed : {1u, 2u}) {
    const auto rs = collapse_runouts<3>(as, [seed](dem::ColumnCollapse<double>& c) {
      c.tank_length = 0.3, c.slab_width = 8, c.rough_base = true, c.seed = seed;
    });
    std::printf("seed %u: exponent %.3f\n", seed, loglog_slope(as, rs));
    for (std::size_t i = 0; i < as.size(); ++i) mean[i] += rs[i] / 2;
  }
  expect_in_band(as, mean);
}
