// Stokes drag on a sphere in a periodic simple cubic array against Zick & Homsy 1982
// (J. Fluid Mech. 115:13-26, Table 2; tests/data/zick_homsy_drag_dilute.csv).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lbdem/coupling/periodic_array.hpp"
#include "lbdem/lbm.hpp"

namespace {
using namespace lbdem;
using lattice::D3Q19;

struct ZHRow {
  double phi, chi, K;
};
std::vector<ZHRow> zick_homsy() {
  std::ifstream in(std::string(LBDEM_TEST_DATA_DIR) + "/zick_homsy_drag_dilute.csv");
  std::vector<ZHRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'p') continue;
    ZHRow r{};
    std::sscanf(line.c_str(), "%lf,%lf,%lf", &r.phi, &r.chi, &r.K);
    rows.push_back(r);
  }
  return rows;
}

template <class Collision, class Scheme>
double drag_error(const ZHRow& row, index_t cells, double* K_out = nullptr) {
  coupling::ArrayDragCase c;
  c.cells = cells;
  c.radius = row.chi * double(cells) / 2;  // chi = 2a/L
  c.tau = 1.0;
  // Body force for U ~ 1e-3 (Re ~ 1e-2): g = U 6 pi mu a K / L^3.
  c.body_force = 1e-3 * 6 * M_PI * (1.0 / 6) * c.radius * row.K / std::pow(double(cells), 3);
  c.steady_tolerance = 1e-6;
  const auto r = coupling::periodic_array_drag<D3Q19, double, Collision, Scheme>(c);
  EXPECT_TRUE(r.converged);
  // At steady state the PSM force balances what the drive puts into the fluid.
  EXPECT_NEAR(r.force_psm, r.force_fluid, 1e-4 * r.force_fluid);
  if (K_out) *K_out = r.K;
  if (std::getenv("LBDEM_PRINT"))
    std::printf("phi %.3f L %ld a %.3f K %.4f ZH %.4f err %+.4f steps %ld\n", row.phi, long(cells),
                c.radius, r.K, row.K, r.K / row.K - 1, r.steps);
  return r.K / row.K - 1;
}

using BGK = lbm::BGK<D3Q19, double>;
using NTTau =
    coupling::Psm<coupling::PlaneCut, coupling::WeightTau, coupling::SolidNobleTorczynski>;

TEST(ArrayDrag, ReferenceTable) {
  const auto rows = zick_homsy();
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_DOUBLE_EQ(rows[0].K, 2.008);
}

// CI size: phi = 0.125 at L = 13 (2a = 8.07 cells per diameter), BGK, tau = 1.
// Measured errors (docs/validation-coupling.md): the paper's configuration -3.8 %, Noble-Torczynski
// with B = eps -6.3 %, with B = eps(tau-1/2)/((1-eps)+(tau-1/2)) -19.3 % (this weighting shrinks
// the hydrodynamic radius at tau = 1; it falls to -5.8 % at 16 cells per diameter). The bounds are
// those errors with ~1 % margin, so a change of scheme behaviour shows; ctest -L validation runs
// 16 cells per diameter against the 5 % target.
TEST(ArrayDrag, ZickHomsyCi) {
  const auto rows = zick_homsy();
  using NTLin =
      coupling::Psm<coupling::PlaneCut, coupling::WeightLinear, coupling::SolidNobleTorczynski>;
  const double paper = drag_error<BGK, coupling::PaperPsm>(rows[2], 13);
  EXPECT_GT(paper, -0.05);
  EXPECT_LT(paper, -0.03);
  const double lin = drag_error<BGK, NTLin>(rows[2], 13);
  EXPECT_GT(lin, -0.075);
  EXPECT_LT(lin, -0.05);
  const double tau = drag_error<BGK, NTTau>(rows[2], 13);
  EXPECT_GT(tau, -0.205);
  EXPECT_LT(tau, -0.18);
}

}  // namespace

namespace {
template <class Scheme>
double torque_ratio(index_t cells, double radius) {
  const auto r = coupling::rotating_sphere_torque<D3Q19, double, BGK, Scheme>(cells, radius, 1.0,
                                                                              1e-4, 20000, 1e-5);
  EXPECT_TRUE(r.converged);
  if (std::getenv("LBDEM_PRINT"))
    std::printf("torque L %ld a %.2f ratio %.4f steps %ld\n", long(cells), radius, r.ratio,
                r.steps);
  return r.ratio;
}

// CI size: a = 3.5 (7 cells per diameter) in a period of 20 cells (a/L = 0.175, phi = 0.022),
// BGK, tau = 1; torque against 8 pi mu a^3 Omega. Measured: the paper's configuration 1.003 and
// Noble-Torczynski with B = eps 0.999 (0.980 and 1.002 at a = 4, L = 24); the periodic images
// change the torque by O((a/L)^3) ~ 0.5 %. A lost factor (2 for the MechSys operator's double
// strength, the sign, a wrong branch vector) is far outside the 3 % band.
TEST(RotatingSphere, TorqueCi) {
  using NTLin =
      coupling::Psm<coupling::PlaneCut, coupling::WeightLinear, coupling::SolidNobleTorczynski>;
  const double paper = torque_ratio<coupling::PaperPsm>(20, 3.5);
  EXPECT_NEAR(paper, 0.98, 0.03);
  const double lin = torque_ratio<NTLin>(20, 3.5);
  EXPECT_NEAR(lin, 1.0, 0.03);
}
}  // namespace
