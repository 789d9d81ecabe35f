// The collapse study's analysis pieces on synthetic data with known answers: the stage rule
// (cg/study/stages.hpp), the binary series (series_file.hpp), the RVE grid and its node blocks
// (scene.hpp), the ratios of an average (average.hpp: rheology_of_mean), the fast-flow fits
// over a selection (fit.hpp) and the G_0 estimate (phase.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "lbdem/cg.hpp"
#include "lbdem/cg/study/scene.hpp"
#include "lbdem/cg/study/series_file.hpp"
#include "lbdem/cg/study/stages.hpp"

namespace {

using namespace lbdem::cg;
using namespace lbdem::cg::study;
using lbdem::index_t;

// --- stages ------------------------------------------------------------------------------------

struct Record {
  std::vector<double> G;
  std::vector<std::uint8_t> defined;
  explicit Record(int n, double g = 1e-5) : G(n, g), defined(n, 1) {}
};

TEST(Stages, FastFlowRunsFromTheFirstToTheLastFluidSampleOfTheSmoothedG) {
  // G: creeping 1e-4 until sample 20, fluid-like 0.02 for samples 20 .. 60 with a two-sample
  // dip to 1e-4 at 40 and 41, creeping after; a one-sample spike to 1 at 80 and a two-sample spike
  // at 90, 91 (a grain bouncing through the deposit). The median of 5 removes spikes of up to 2
  // samples and keeps the edges where they are: fast flow = [20, 60].
  Record r(120, 1e-4);
  for (int k = 20; k <= 60; ++k) r.G[k] = 0.02;
  r.G[40] = r.G[41] = 1e-4;
  r.G[80] = 1.0;
  r.G[90] = r.G[91] = 1.0;
  const StageRule rule{0.002, 5};
  const StageSpan s = stages(r.G, r.defined, rule);
  EXPECT_EQ(s.first, 20);
  EXPECT_EQ(s.last, 60);
  EXPECT_EQ(s.at(19), Stage::initiation);
  EXPECT_EQ(s.at(20), Stage::fast_flow);
  EXPECT_EQ(s.at(40), Stage::fast_flow);  // the dip stays inside the stage
  EXPECT_EQ(s.at(60), Stage::fast_flow);
  EXPECT_EQ(s.at(61), Stage::deposition);
  EXPECT_EQ(s.at(119), Stage::deposition);
  // Without smoothing the spikes end the fast flow at 91; a median of 3 removes only the
  // one-sample spike (last = 91 still); of 7, both.
  EXPECT_EQ(stages(r.G, r.defined, {0.002, 1}).last, 91);
  EXPECT_EQ(stages(r.G, r.defined, {0.002, 3}).last, 91);
  EXPECT_EQ(stages(r.G, r.defined, {0.002, 7}).last, 60);
  // Exactly G_0 is not fluid-like (the classification's G > G_0).
  Record edge(10, 0.002);
  EXPECT_FALSE(stages(edge.G, edge.defined, rule).flowed());
}

TEST(Stages, NeverFluidAndInitiallyEmptyRecords) {
  // Never above G_0: one stage, no_flow, whatever the noise below G_0.
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-8, -2.75);  // G up to 10^-2.75 = 0.0018 < G_0
  Record quiet(200);
  for (auto& g : quiet.G) g = std::pow(10.0, u(gen));
  const StageSpan q = stages(quiet.G, quiet.defined, {});
  EXPECT_FALSE(q.flowed());
  EXPECT_EQ(q.at(0), Stage::no_flow);
  EXPECT_EQ(q.at(199), Stage::no_flow);
  // An RVE the front reaches at sample 30 (undefined before: empty), fluid 30 .. 44, then
  // settled. Undefined samples do not vote: the window must be at least half defined.
  Record front(100, 1e-5);
  for (int k = 0; k < 30; ++k) front.defined[k] = 0, front.G[k] = 0;
  for (int k = 30; k < 45; ++k) front.G[k] = 0.05;
  const StageSpan f = stages(front.G, front.defined, {});
  EXPECT_EQ(f.first, 30);
  EXPECT_EQ(f.last, 44);
  EXPECT_EQ(f.at(10), Stage::initiation);
  // A window with fewer than half its samples defined gives no smoothed value.
  Record sparse(9, 0.05);
  for (int k = 0; k < 9; ++k) sparse.defined[k] = k == 4 ? 1 : 0;
  EXPECT_FALSE(stages(sparse.G, sparse.defined, {}).flowed());
  EXPECT_EQ(stages(sparse.G, sparse.defined, {0.002, 1}).first, 4);
}

TEST(Stages, BadRulesAreRefused) {
  Record r(5);
  try {
    (void)stages(r.G, r.defined, {0.002, 4});
    FAIL();
  } catch (const lbdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("window 4 must be odd, in 1 .. 63"), std::string::npos);
  }
}

// --- the ratios of an average -----------------------------------------------------------------

TEST(AveragingOrder, RatiosOfTheMeanAreEvaluatedFromTheMeanStressAndGradient) {
  // One 2D RVE, two snapshots of a simple shear state σ = [[P, s], [s, P]] (τ = |s|), ∂_y v_x = g:
  //   1: P = 1, s = 0.5, g = 1     μ = 0.5,  γ̇ = 1
  //   2: P = 3, s = 0.5, g = 3     μ = 1/6,  γ̇ = 3
  // The mean of μ is 1/3, but μ of the mean stresses is 0.5 / 2 = 0.25; I of the means uses
  // γ̇ = 2, P = 2: I = 2 d / sqrt(2 / ρ_s); η = 0.5 / 2 = 0.25 (the mean η is (0.5 + 1/6)/2).
  const auto make = [](double P, double s, double g) {
    RawFields<2> raw;
    raw.grid = Grid<2>::make({0, 0}, {3, 3}, 0b11, 1.0);  // 3 x 3 RVEs, the centre one tested
    using L = RawLayout<2>;
    raw.data.assign(static_cast<std::size_t>(9 * L::size), 0.0);
    for (index_t c = 0; c < 9; ++c) {
      double* q = raw.data.data() + c * L::size;
      const double y = raw.grid.centre(1, raw.grid.cell(c)[1]);
      q[L::vol] = 0.6, q[L::mass] = 0.6 * 2.5, q[L::num] = 1, q[L::rad] = 0.5;
      q[L::mom + 0] = q[L::mass] * g * y;  // v_x = g y, no fluctuation: T = 0, σ^k = 0
      q[L::nv + 0] = g * y;
      q[L::nv2] = g * y * g * y;
      q[L::mvv + 0] = q[L::mass] * g * y * g * y;
      q[L::nx + 0] = 1.5, q[L::nx + 1] = y;
      q[L::mx + 0] = 1.5 * q[L::mass], q[L::mx + 1] = y * q[L::mass];
      q[L::sc + 0] = P, q[L::sc + 3] = P, q[L::sc + 1] = s, q[L::sc + 2] = s;
    }
    return RheologyFields::evaluate(raw, {.eta_f = 0.01, .subtract_mean_shear = false});
  };
  const auto a = make(1, 0.5, 1), b = make(3, 0.5, 3);
  const index_t c = 4;
  ASSERT_NEAR(a("mu", c), 0.5, 1e-14);
  ASSERT_NEAR(b("mu", c), 1.0 / 6, 1e-14);
  ASSERT_NEAR(b("gamma_dot", c), 3, 1e-12);
  FieldAverage avg;
  avg.add(a);
  avg.add(b);
  const FieldTable mean = avg.mean();
  EXPECT_NEAR(mean("mu", c), 1.0 / 3, 1e-14);  // the mean of the values: not the rheology
  const FieldTable r = rheology_of_mean<2>(mean, {.eta_f = 0.01});
  EXPECT_NEAR(r("P", c), 2.0, 1e-14);
  EXPECT_NEAR(r("tau", c), 0.5, 1e-14);
  EXPECT_NEAR(r("mu", c), 0.25, 1e-14);
  EXPECT_NEAR(r("gamma_dot", c), 2.0, 1e-12);
  EXPECT_NEAR(r("eta", c), 0.25, 1e-12);
  const double rho_s = 2.5, d = 1.0;
  EXPECT_NEAR(r("I", c), 2.0 * d / std::sqrt(2.0 / rho_s), 1e-12);
  EXPECT_NEAR(r("J", c), 2.0 * 0.01 / 2.0, 1e-14);
  EXPECT_TRUE(r.defined("G", c));
  // An RVE never occupied stays empty; one never with a gradient, no_gradient.
  FieldAverage none;
  FieldTable e = a;
  for (auto& f : e.flags) f |= empty;
  none.add(e);
  const FieldTable re = rheology_of_mean<2>(none.mean(), {.eta_f = 0.01});
  EXPECT_TRUE(re.flags[c] & empty);
  EXPECT_FALSE(re.defined("mu", c));
  EXPECT_TRUE(re.defined("phi", c));
}

// --- fits and thresholds ----------------------------------------------------------------------

TEST(FastFlowFit, RecoversKnownLawsFromTheSelectedSamplesWithinTheirStandardErrors) {
  // Samples of three stages: the fast-flow ones follow the paper's laws plus noise, the others
  // (selection 0) another law at the same G: a fit over all is far off, the selection's must
  // recover μ_c, a, φ_c, b within their standard errors: over 400 realizations the truth lies
  // within 1 (2) reported standard errors in 68 % (95 %) of them (binomial s.d. 2.3 % (1.1 %):
  // bounds at about 3 s.d.), the estimates are unbiased and their scatter matches the mean
  // reported standard error (within 15 %).
  using P = PaperFastFlow;
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> lg(-2.6, -0.5);
  std::normal_distribution<double> noise(0, 1);
  struct Param {
    const char* name;
    double truth;
    std::vector<double> est, se;
  };
  Param ps[] = {{"mu_c", P::mu_c, {}, {}},
                {"a", P::a, {}, {}},
                {"phi_c", P::phi_c, {}, {}},
                {"b", P::b, {}, {}}};
  for (int rep = 0; rep < 400; ++rep) {
    std::vector<double> G, mu, phi;
    std::vector<std::uint8_t> use;
    for (int i = 0; i < 300; ++i) {
      const double g = std::pow(10.0, lg(gen));
      const bool fast = i % 3 == 0;
      G.push_back(g);
      use.push_back(fast ? 1 : 0);
      mu.push_back(fast ? P::mu_c * (1 + P::a * std::sqrt(g)) + 0.03 * noise(gen) : 0.9);
      phi.push_back(fast ? P::phi_c * (1 - P::b * std::sqrt(g)) + 0.004 * noise(gen) : 0.6);
    }
    const FastFlowFit f = fit_fast_flow(G, mu, phi, P::G_0, use);
    if (rep == 0) {
      EXPECT_EQ(f.mu.n, 100);
      EXPECT_GE(f.mu.G_min, P::G_0);
      const FastFlowFit all = fit_fast_flow(G, mu, phi, P::G_0);
      EXPECT_GT(std::abs(all.a() - P::a), 10 * all.mu.se_k);  // the other stages bias it
    }
    const double e[4] = {f.mu_c(), f.a(), f.phi_c(), f.b()};
    const double se[4] = {f.mu.se_c, f.mu.se_k, f.phi.se_c, f.phi.se_k};
    for (int k = 0; k < 4; ++k) ps[k].est.push_back(e[k]), ps[k].se.push_back(se[k]);
  }
  for (const Param& p : ps) {
    const auto n = static_cast<double>(p.est.size());
    double m = 0, s = 0, mse = 0, in1 = 0, in2 = 0;
    for (std::size_t i = 0; i < p.est.size(); ++i) {
      m += p.est[i] / n, mse += p.se[i] / n;
      const double z = std::abs(p.est[i] - p.truth) / p.se[i];
      in1 += z <= 1 ? 1 / n : 0;
      in2 += z <= 2 ? 1 / n : 0;
    }
    for (double e : p.est) s += (e - m) * (e - m);
    s = std::sqrt(s / (n - 1));
    EXPECT_NEAR(m, p.truth, 3 * s / std::sqrt(n)) << p.name;
    EXPECT_NEAR(mse / s, 1.0, 0.15) << p.name;
    EXPECT_NEAR(in1, 0.683, 0.07) << p.name;
    EXPECT_NEAR(in2, 0.954, 0.035) << p.name;
    std::printf(
        "  %-5s mean %.4f (true %.4f), scatter %.4f, mean stderr %.4f, within 1/2 se: "
        "%.2f / %.2f\n",
        p.name, m, p.truth, s, mse, in1, in2);
  }
}

TEST(GZeroEstimate, FindsTheMinimumOfMuOverG) {
  // μ(G) = μ_c (1 + a √G) above G_0 = 0.002, rising as (G_0/G)^0.2 below it (the creeping
  // branch), 3 % noise, G log-uniform over 1e-7 .. 0.3: the least binned median must fall in the
  // bin of G_0 (5 bins per decade: within a factor 10^0.2 of it).
  using P = PaperFastFlow;
  std::mt19937 gen(23);
  std::uniform_real_distribution<double> lg(-7, std::log10(0.3));
  std::normal_distribution<double> noise(0, 0.03);
  std::vector<double> G, mu;
  const double at0 = P::mu_c * (1 + P::a * std::sqrt(P::G_0));
  for (int i = 0; i < 20000; ++i) {
    const double g = std::pow(10.0, lg(gen));
    const double m =
        g >= P::G_0 ? P::mu_c * (1 + P::a * std::sqrt(g)) : at0 * std::pow(P::G_0 / g, 0.2);
    G.push_back(g);
    mu.push_back(m * (1 + noise(gen)));
  }
  const G0Estimate e = estimate_g_zero(G, mu, 5, 10);
  EXPECT_TRUE(e.found);
  EXPECT_GT(e.G_0, P::G_0 / std::pow(10.0, 0.2));
  EXPECT_LT(e.G_0, P::G_0 * std::pow(10.0, 0.2));
  EXPECT_NEAR(e.mu_min, at0, 0.05 * at0);
  std::printf("  G_0 estimate %.3g (true %.3g), min median mu %.3f\n", e.G_0, P::G_0, e.mu_min);
  // Monotone μ: the minimum is at an end, reported as not found.
  std::vector<double> rising(G.size());
  for (std::size_t i = 0; i < G.size(); ++i) rising[i] = 0.4 + G[i];
  EXPECT_FALSE(estimate_g_zero(G, rising).found);
}

// --- RVE grid and the binary series -------------------------------------------------------------

TEST(StudyGrid, NodesAreTheCubeCornersAndTheirRvesTheFourCubesAround) {
  CollapseScene s;
  s.column_length = 0.09, s.column_height = 0.12, s.tank_length = 0.38, s.base = 0.003;
  const auto g = StudyGrid<2>::make(s, {});
  // 0.38 / 0.009 = 42.2: 42 cubes of 0.38/42 along x; ⌈1.25 · 0.12 / 0.009⌉ = 17 up.
  EXPECT_EQ(g.cells.n[0], 42);
  EXPECT_NEAR(g.cells.h[0], 0.38 / 42, 1e-15);
  EXPECT_EQ(g.cells.n[1], 17);
  EXPECT_NEAR(g.cells.h[1], 0.009, 1e-15);
  EXPECT_EQ(g.nx(), 41);
  EXPECT_EQ(g.nz(), 16);
  EXPECT_NEAR(g.x(0), 0.38 / 42, 1e-15);  // the first interior corner
  EXPECT_NEAR(g.z(0), 0.003 + 0.009, 1e-15);
  EXPECT_NEAR(g.rve(0), 2 * 0.38 / 42, 1e-15);
  // Probes at the nearest node; C1 (0.25 L_i, 0.08 H_i) = (0.0225, 0.0126): node (2ℓx, base + ℓ).
  const index_t c1 = g.node_of(default_probes()[0]);
  EXPECT_NEAR(g.x(c1), 2 * 0.38 / 42, 1e-15);
  EXPECT_NEAR(g.z(c1), 0.012, 1e-15);
  EXPECT_TRUE(g.inside_column(c1));
  EXPECT_FALSE(g.inside_column(g.node_of(default_probes()[5])));  // C6, beyond the gate
  // block_to_nodes: each node's densities are the mean of its four cubes'.
  RawFields<2> cells, nodes;
  cells.grid = g.cells;
  using L = RawLayout<2>;
  cells.data.assign(static_cast<std::size_t>(g.cells.size() * L::size), 0.0);
  for (index_t c = 0; c < g.cells.size(); ++c) cells.data[c * L::size + L::vol] = double(c);
  nodes.grid = g.nodes;
  block_to_nodes(cells, 2, nodes);
  const index_t nx = g.cells.n[0];
  for (index_t k = 0; k < g.nz(); ++k)
    for (index_t i = 0; i < g.nx(); ++i) {
      const index_t c = i + nx * k;
      const double expect = (c + (c + 1) + (c + nx) + (c + nx + 1)) / 4.0;
      EXPECT_DOUBLE_EQ(nodes.phi(i + g.nx() * k), expect);
    }
}

TEST(SeriesFile, FramesReadBackAsWrittenAndACutFrameIsNotCounted) {
  const auto dir = std::filesystem::temp_directory_path() / "lbdem_cg_series";
  std::filesystem::create_directories(dir);
  const auto path = dir / "f.cgs";
  const Grid<3> grid = Grid<3>::make({0, 0, 0}, {4, 1, 3}, 0b101, 1.0);
  FieldTable t(grid.size());
  t.add("phi", 0);
  t.add("mu", no_pressure);
  {
    SeriesWriter w(path, grid, 2, t);
    for (int k = 0; k < 3; ++k) {
      for (index_t i = 0; i < t.n; ++i) {
        t.at(0, i) = 0.1 * k + 0.01 * i;
        t.at(1, i) = i % 2 ? 0.0 : 0.5 + k;
        t.flags[i] = i % 2 ? no_pressure : 0u;
      }
      w.write(0.01 * k, t);
    }
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);  // cut the last
  SeriesReader r(path);
  EXPECT_EQ(r.frames(), 2);
  EXPECT_EQ(r.header().names, (std::vector<std::string>{"phi", "mu"}));
  EXPECT_EQ(r.header().undefined_if[1], static_cast<std::uint32_t>(no_pressure));
  const Grid<3> back = r.header().grid<3>();
  EXPECT_EQ(back.n, grid.n);
  EXPECT_EQ(back.mask, grid.mask);
  EXPECT_DOUBLE_EQ(back.hi[0], 4);
  FieldTable u;
  EXPECT_DOUBLE_EQ(r.read(1, u), 0.01);
  for (index_t i = 0; i < u.n; ++i) {
    EXPECT_FLOAT_EQ(static_cast<float>(u("phi", i)), static_cast<float>(0.1 + 0.01 * i));
    EXPECT_EQ(u.defined("mu", i), i % 2 == 0);
  }
  EXPECT_DOUBLE_EQ(r.time(0), 0.0);
  try {
    (void)r.read(2, u);
    FAIL();
  } catch (const lbdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2 of 0 .. 1"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "bad.cgs") << "not a series file at all, but long enough to hold a header "
                                    "of one hundred and four bytes, which it does now.....";
  try {
    SeriesReader bad(dir / "bad.cgs");
    FAIL();
  } catch (const lbdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a cg series file"), std::string::npos) << e.what();
  }
}

// Found by tests/fuzz/fuzz_cg_series_file (UBSan: null pointer passed to memcpy): a header with
// no RVEs along an axis made every frame empty, and reading one copied into a null pointer; a
// grid whose frame size overflows is refused too.
TEST(SeriesFile, EmptyOrOversizedGridsAreRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "lbdem_cg_series";
  std::filesystem::create_directories(dir);
  const auto path = dir / "g.cgs";
  const Grid<2> grid = Grid<2>::make({0, 0}, {2, 1}, 0b01, 1.0);
  FieldTable t(grid.size());
  t.add("phi", 0);
  {
    SeriesWriter w(path, grid, 1, t);
    w.write(0.0, t);
  }
  for (const std::uint32_t n : {0u, 0xFFFFFFFFu}) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    for (const std::streamoff at : {32, 36, 40}) {  // n[0], n[1], n[2]
      f.seekp(at);
      f.write(reinterpret_cast<const char*>(&n), 4);
    }
    f.close();
    try {
      SeriesReader r(path);
      FAIL() << "accepted a grid of " << n << "^3 RVEs";
    } catch (const lbdem::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("an RVE grid of " + std::to_string(n) + " x "),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("is empty or too large"), std::string::npos);
    }
  }
}

}  // namespace
