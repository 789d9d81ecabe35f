// Full-size validation runs (ctest -L validation; minutes, not seconds):
//  - lid-driven cavity at N = 128 against Ghia, Ghia & Shin 1982 (J. Comput. Phys. 48:387,
//    Tables I and II), Re = 100 and 400, max centreline deviation <= 0.02 U_lid for BGK, TRT and
//    MRT (the Re = 400 v point at x = 0.9063 is Ghia's known misprint and is skipped);
//  - 3D Taylor-Green decay at 64^3: viscosity within 1 % for D3Q19 (BGK, MRT) and D3Q27
//    (BGK, TRT);
//  - the largest stable lid velocity against tau for each operator on lbmpy's 40^2 cavity
//    (printed as the table of docs/validation-lbm.md and written to stability_map.csv in the
//    test's build folder, LBDEM_TEST_OUTPUT_DIR).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cavity.hpp"
#include "lbdem/lbm.hpp"
#include "support.hpp"

namespace {

using namespace lbdem;
using namespace lbdem::lbm;
using lattice::D2Q9;
using lattice::D3Q19;
using lattice::D3Q27;

template <class C, class S = AA, class T = double>
void cavity_case(double re, const char* label) {
  const auto r = lbdem_test::run_cavity<C, S, T>(128, re, 0.1, int(re), 400000);
  std::printf(
      "[cavity-128] Re=%g %-4s %-8s %-6s: max |u - Ghia| = %.4f, max |v - Ghia| = %.4f "
      "(%lld steps)\n",
      re, label, S::name, sizeof(T) == 8 ? "double" : "float", r.dev_u, r.dev_v, r.steps);
  EXPECT_LE(r.dev_u, 0.02) << label;
  EXPECT_LE(r.dev_v, 0.02) << label;
}

TEST(CavityValidation, Re100N128) {
  cavity_case<BGK<D2Q9, double>>(100, "bgk");
  cavity_case<TRT<D2Q9, double>, TwoGrid>(100, "trt");
  cavity_case<MRT<D2Q9, double>>(100, "mrt");
  cavity_case<BGK<D2Q9, float>, AA, float>(100, "bgk");
}

TEST(CavityValidation, Re400N128) {
  cavity_case<BGK<D2Q9, double>>(400, "bgk");
  cavity_case<TRT<D2Q9, double>, TwoGrid>(400, "trt");
  cavity_case<MRT<D2Q9, double>>(400, "mrt");
}

// --- 3D Taylor-Green at 64^3 (same set-up as test_taylor_green.cpp at 32^3) --------------------
using lbdem_test::kinetic_energy;

template <class L, class C>
void tg3d(C c, const char* label) {
  const int N = 64;
  const double u0 = 0.001, k = 2 * M_PI / N;
  Domain<3> d;
  d.size = {N, N, N};
  Fluid<L, double, C, AA> f(d, c);
  lbdem_test::taylor_green_3d(f, N, u0);
  f.run(80);
  const double e0 = kinetic_energy(f);
  f.run(320);
  const double e1 = kinetic_energy(f);
  const double nu_meas = std::log(e0 / e1) / 320 / (6 * k * k);
  const double err = nu_meas / f.viscosity() - 1;
  std::printf("[taylor-green] 3D 64^3 %-5s %-4s nu = %.5f measured %.5f error %+.3f %%\n", L::name,
              label, f.viscosity(), nu_meas, 100 * err);
  EXPECT_LT(std::abs(err), 0.01) << L::name << " " << label;
}

TEST(TaylorGreenValidation, ThreeD64) {
  tg3d<D3Q19>(BGK<D3Q19, double>(0.8), "bgk");
  tg3d<D3Q19>(TRT<D3Q19, double>(0.8), "trt");
  tg3d<D3Q19>(MRT<D3Q19, double>(0.8), "mrt");
  tg3d<D3Q27>(BGK<D3Q27, double>(0.8), "bgk");
  tg3d<D3Q27>(TRT<D3Q27, double>(0.8), "trt");
}

// --- stability map ---------------------------------------------------------------------------
template <class C>
bool stable(double tau, double u_lid, long long steps) {
  Fluid<D2Q9, double, C, AA> f(lbdem_test::cavity_domain(40, u_lid), C(tau));
  MonitorSettings m;
  m.every = 50;
  f.set_monitor(m);
  try {
    f.run(steps);
  } catch (const StabilityError&) {
    return false;
  }
  return true;
}

/// Largest lid speed in [lo, hi] that runs `steps` steps without the monitor stopping it
/// (bisection; assumes stability is monotone in u_lid, which holds for these runs).
template <class C>
double largest_stable(double tau, long long steps) {
  double lo = 0.0, hi = 0.3;
  if (stable<C>(tau, hi, steps)) return hi;
  for (int it = 0; it < 9; ++it) {
    const double mid = 0.5 * (lo + hi);
    (stable<C>(tau, mid, steps) ? lo : hi) = mid;
  }
  return lo;
}

TEST(StabilityMap, LargestStableLidVelocityAgainstTau) {
  auto old = set_warning_handler([](const std::string&) {});
  const std::vector<double> taus = {0.5001, 0.501, 0.505, 0.51, 0.52, 0.55, 0.6, 0.8, 1.0};
  const long long steps = 10000;
  std::ofstream csv(LBDEM_TEST_OUTPUT_DIR "/stability_map.csv");
  csv << "tau,bgk,trt,mrt\n";
  std::printf(
      "\n| tau | nu | BGK | TRT (Lambda=1/4) | MRT (LL2000 rates) |\n|---|---|---|---|---|\n");
  std::vector<double> bgk, trt, mrt;
  for (double tau : taus) {
    bgk.push_back(largest_stable<BGK<D2Q9, double>>(tau, steps));
    trt.push_back(largest_stable<TRT<D2Q9, double>>(tau, steps));
    mrt.push_back(largest_stable<MRT<D2Q9, double>>(tau, steps));
    std::printf("| %.4f | %.2e | %.4f | %.4f | %.4f |\n", tau, (tau - 0.5) / 3, bgk.back(),
                trt.back(), mrt.back());
    csv << tau << ',' << bgk.back() << ',' << trt.back() << ',' << mrt.back() << '\n';
  }
  set_warning_handler(old);
  // Sanity of the map itself: the stable range widens with tau for every operator.
  EXPECT_LE(bgk.front(), bgk.back());
  EXPECT_LE(trt.front(), trt.back());
  EXPECT_LE(mrt.front(), mrt.back());
}

}  // namespace
