// λ(St) and G (cg/numbers.hpp), the G-law fits (cg/fit.hpp), G_Y estimation (cg/phase.hpp) and
// time/ensemble averaging (cg/average.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "lbdem/cg/average.hpp"
#include "lbdem/cg/fields.hpp"
#include "lbdem/cg/fit.hpp"
#include "lbdem/cg/numbers.hpp"
#include "lbdem/cg/phase.hpp"

namespace {

using namespace lbdem::cg;

// Reference λ in long double by a different route than the library: for x = 18/St >= 0.5 the
// formula as written (no harmful cancellation there: 18 - St E >= 18 (1 - 0.79)); below, the
// closed series 1 - E/x = Σ_{k>=1} (-1)^{k+1} x^k/(k+1)! and E = x Σ (-x)^k/(k+1)!,
// λ = E / (18 (1 - E/x)), 40 terms. Tolerance: 1e-15 (5 ulp of double).
long double lambda_reference(long double st) {
  const long double x = 18.0L / st;
  if (x >= 0.5L) {
    const long double e = -std::expm1(-x);
    return e / (18.0L - st * e);
  }
  long double term = 1, e_over_x = 0, one_minus = 0;  // term = (-x)^k / (k+1)!
  for (int k = 0; k < 40; ++k) {
    term = (k == 0) ? 1.0L : term * (-x) / (k + 1);
    e_over_x += term;
    if (k >= 1) one_minus -= term;
  }
  return x * e_over_x / (18.0L * one_minus);
}

TEST(LambdaSt, MatchesHighPrecisionReferenceFrom1em12To1e12) {
  double worst = 0;
  for (int k = -120; k <= 120; ++k) {
    const double st = std::pow(10.0, k / 10.0);
    const long double ref = lambda_reference(st);
    const double rel = static_cast<double>(std::abs(lambda_st(st) - ref) / ref);
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-15) << "St = " << st;
    // float: a few float ulp.
    EXPECT_LT(std::abs(lambda_st(static_cast<float>(st)) - static_cast<float>(ref)) / ref, 4e-7)
        << "St = " << st;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("  lambda(St), St = 1e-12 .. 1e12: worst relative error %.2e\n", worst);
}

TEST(LambdaSt, IsMonotoneWithTheLimits1Over18And1Over9) {
  EXPECT_DOUBLE_EQ(lambda_st(0.0), 1.0 / 18);
  EXPECT_DOUBLE_EQ(lambda_st(std::numeric_limits<double>::infinity()), 1.0 / 9);
  // Small St: λ = (1 + St/18 + O(St²)) / 18 (as x/(x - 1) / 18 with x = 18/St).
  EXPECT_NEAR(lambda_st(1e-12), (1 + 1e-12 / 18) / 18, 1e-17);
  // Large St: λ = 1/9 - 1/(3 St) + O(St^-2).
  EXPECT_NEAR(lambda_st(1e12), 1.0 / 9 - 1.0 / 3e12, 1e-20);
  double prev = 0;
  for (int k = -1200; k <= 1200; ++k) {
    const double l = lambda_st(std::pow(10.0, k / 100.0));
    EXPECT_GE(l, prev) << "k = " << k;
    EXPECT_GE(l, 1.0 / 18);
    EXPECT_LE(l, 1.0 / 9);
    prev = l;
  }
  // The naive formula fails where the stable one does not: at St = 1e12 it loses every digit.
  const double st = 1e12, e = 1 - std::exp(-18 / st);
  const double naive = e / (18 - st * e);
  EXPECT_GT(std::abs(naive - 1.0 / 9), 1e-6);
}

TEST(GNumber, CombinesJAndInertia) {
  // Viscous limit: G -> 12 J (1 + I²/(18 J)) with St = I²/J small.
  const double I = 1e-4, J = 1e-2;
  EXPECT_NEAR(g_number(I, J), 12 * (J + lambda_st(I * I / J) * I * I), 1e-18);
  EXPECT_NEAR(g_number(I, 0.0), 12 * I * I / 9, 1e-20);  // dry grains
}

// The paper's G-law parameters, read from the reference table copied with its citation.
std::map<std::string, double> paper_parameters() {
  std::ifstream in(std::string(LBDEM_TEST_DATA_DIR) + "/rheology_parameters.csv");
  EXPECT_TRUE(in.good());
  std::map<std::string, double> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f(1);
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"')
        quoted = !quoted;
      else if (ch == ',' && !quoted)
        f.emplace_back();
      else
        f.back() += ch;
    }
    if (f.size() >= 3 && f[0].find("G^0.5") != std::string::npos) out[f[1]] = std::stod(f[2]);
  }
  return out;
}

TEST(GLawFit, RecoversThePapersParametersFromSyntheticNoisyData) {
  const auto p = paper_parameters();
  ASSERT_EQ(p.count("mu_c") + p.count("a") + p.count("phi_c") + p.count("b"), 4u);
  EXPECT_DOUBLE_EQ(p.at("phi_c"), 0.578);
  EXPECT_DOUBLE_EQ(p.at("mu_c"), 0.44);
  EXPECT_DOUBLE_EQ(p.at("a"), 2.7);
  EXPECT_DOUBLE_EQ(p.at("b"), 0.32);
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> lg(-4, -0.5);  // G from 1e-4 to 0.3
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> G, mu, phi;
  for (int i = 0; i < 400; ++i) {
    const double g = std::pow(10.0, lg(gen));
    G.push_back(g);
    const bool fluid = g >= 0.002;
    // Below G_0 the data follow another law: the fit must ignore them.
    mu.push_back(fluid ? p.at("mu_c") * (1 + p.at("a") * std::sqrt(g)) + 0.02 * noise(gen) : 5.0);
    phi.push_back(fluid ? p.at("phi_c") * (1 - p.at("b") * std::sqrt(g)) + 0.005 * noise(gen)
                        : 0.0);
  }
  const GLawFit fm = fit_g_law(G, mu, 0.002), fp = fit_g_law(G, phi, 0.002);
  EXPECT_NEAR(fm.c, p.at("mu_c"), 3 * fm.se_c);
  EXPECT_NEAR(fm.k, p.at("a"), 3 * fm.se_k);
  EXPECT_NEAR(fp.c, p.at("phi_c"), 3 * fp.se_c);
  EXPECT_NEAR(-fp.k, p.at("b"), 3 * fp.se_k);
  EXPECT_LT(fm.se_k, 0.2);  // the errors are informative, not huge
  std::printf(
      "  fit: mu_c = %.4f +- %.4f, a = %.3f +- %.3f, phi_c = %.4f +- %.4f, b = %.3f +- %.3f"
      " (n = %lld)\n",
      fm.c, fm.se_c, fm.k, fm.se_k, fp.c, fp.se_c, -fp.k, fp.se_k, static_cast<long long>(fm.n));
  EXPECT_NEAR(fm.rms, 0.02, 0.003);
}

TEST(GLawFit, StandardErrorsMatchTheScatterOverRealizations) {
  // 400 data sets of 60 points with known parameters: the mean reported standard error must
  // match the spread of the estimates (within 15 %), and the estimates must be unbiased.
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> lg(-2.7, -0.5);
  std::normal_distribution<double> noise(0, 0.03);
  std::vector<double> ks, ses;
  for (int r = 0; r < 400; ++r) {
    std::vector<double> G, y;
    for (int i = 0; i < 60; ++i) {
      const double g = std::pow(10.0, lg(gen));
      G.push_back(g);
      y.push_back(0.44 * (1 + 2.7 * std::sqrt(g)) + noise(gen));
    }
    const GLawFit f = fit_g_law(G, y, 0.002);
    ks.push_back(f.k);
    ses.push_back(f.se_k);
  }
  double m = 0, s = 0, se = 0;
  for (std::size_t i = 0; i < ks.size(); ++i) m += ks[i], se += ses[i];
  m /= ks.size();
  se /= ks.size();
  for (double k : ks) s += (k - m) * (k - m);
  s = std::sqrt(s / (ks.size() - 1));
  EXPECT_NEAR(m, 2.7, 3 * s / std::sqrt(400.0));
  EXPECT_NEAR(se / s, 1.0, 0.15);
  std::printf("  fit realizations: mean a = %.4f, scatter %.4f, mean reported stderr %.4f\n", m, s,
              se);
}

TEST(GLawFit, RejectsTooFewPoints) {
  const std::vector<double> G{0.01, 0.02, 1e-5}, y{1, 2, 3};
  try {
    fit_g_law(G, y, 0.002);
    FAIL();
  } catch (const lbdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only 2 samples with G >= G_0 = 0.002"), std::string::npos)
        << e.what();
  }
}

TEST(Phase, ClassifiesByGyAndG0) {
  EXPECT_EQ(classify(1e-6, 1e-5, 0.002), State::solid);
  EXPECT_EQ(classify(1e-5, 1e-5, 0.002), State::solid);
  EXPECT_EQ(classify(1e-3, 1e-5, 0.002), State::creeping);
  EXPECT_EQ(classify(0.01, 1e-5, 0.002), State::fluid);
}

TEST(Phase, EstimatesGyWhereThePackingFirstDilates) {
  // φ stays at 0.60 up to G_Y = 1e-5, then drops by 0.01 per decade; noise 0.002.
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> lg(-8, -1);
  std::normal_distribution<double> noise(0, 0.002);
  std::vector<double> G, phi;
  for (int i = 0; i < 4000; ++i) {
    const double g = std::pow(10.0, lg(gen));
    G.push_back(g);
    phi.push_back(0.60 - (g > 1e-5 ? 0.01 * std::log10(g / 1e-5) * 4 : 0.0) + noise(gen));
  }
  const YieldEstimate y = estimate_g_yield(G, phi, 0.60, 0.004, 10);
  ASSERT_TRUE(y.found);
  // Departure by 0.004 is reached at 10^0.1 G_Y; bins are 0.1 decade wide.
  EXPECT_GE(y.G_Y, 1e-5);
  EXPECT_LE(y.G_Y, 1e-5 * std::pow(10.0, 0.25));
  std::printf("  G_Y estimate: %.3e (true 1e-5)\n", y.G_Y);
}

TEST(FieldAverage, MeanAndStandardErrorPerValueSkippingUndefined) {
  std::mt19937 gen(9);
  std::normal_distribution<double> noise(0, 0.5);
  FieldAverage avg;
  for (int s = 0; s < 2000; ++s) {
    FieldTable t(2);
    const auto c = t.add("mu", no_pressure);
    t.at(c, 0) = 1.0 + noise(gen);
    t.at(c, 1) = 3.0;
    if (s % 2) t.flags[1] |= no_pressure;  // RVE 1 undefined in every other snapshot
    avg.add(t);
  }
  const FieldTable m = avg.mean(), se = avg.standard_error();
  EXPECT_NEAR(m("mu", 0), 1.0, 4 * 0.5 / std::sqrt(2000.0));
  EXPECT_NEAR(se("mu", 0), 0.5 / std::sqrt(2000.0), 0.1 * 0.5 / std::sqrt(2000.0));
  EXPECT_DOUBLE_EQ(m("mu", 1), 3.0);
  EXPECT_EQ(avg.count()[1], 1000);
  // Never defined -> undefined, stored as 0.
  FieldAverage none;
  FieldTable t(1);
  t.add("eta", no_shear);
  t.flags[0] = no_shear;
  none.add(t);
  EXPECT_FALSE(none.mean().defined("eta", 0));
  EXPECT_EQ(none.mean()("eta", 0), 0.0);
}

}  // namespace
