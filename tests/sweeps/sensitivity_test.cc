// Sensitivity estimators against analytic references: the Ishigami function's Sobol indices (closed
// forms of Ishigami & Homma 1990 / Saltelli et al. 2008 §4.4), Morris on a function with a linear,
// a nonlinear and an inert factor, and the Student-t interval against tabulated quantiles.
#include "sweeps/sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sweeps/designs.h"
#include "sweeps/distributions.h"

namespace aerosens::sweeps {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Distributions, NormalAndStudentQuantilesMatchTables) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167814, 1e-13);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-11);
  EXPECT_NEAR(NormalCdf(NormalQuantile(0.3)), 0.3, 1e-15);
  // t_{0.975, nu} (e.g. Abramowitz & Stegun Table 26.10).
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.706204736, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.302652730, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.228138852, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 15), 2.131449546, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.025, 15), -2.131449546, 1e-8);
  // nu = 2 has the closed form t = (2p - 1) / sqrt(2 p (1 - p)).
  EXPECT_NEAR(StudentTQuantile(0.9, 2), 0.8 / std::sqrt(2 * 0.9 * 0.1), 1e-10);
}

TEST(Summarize, MeanSdAndTInterval) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  const SampleSummary s = Summarize(v);
  EXPECT_EQ(s.n, 11);
  EXPECT_DOUBLE_EQ(s.mean, 6.0);
  EXPECT_NEAR(s.sd, std::sqrt(11.0), 1e-14);  // sum (i - 6)^2 = 110, / 10
  const double half = 2.228138852 * std::sqrt(11.0) / std::sqrt(11.0);
  EXPECT_NEAR(s.ci_low, 6.0 - half, 1e-8);
  EXPECT_NEAR(s.ci_high, 6.0 + half, 1e-8);
  const SampleSummary one = Summarize({3.0});
  EXPECT_EQ(one.mean, 3.0);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_TRUE(std::isnan(one.ci_low));
}

double Ishigami(const std::vector<double>& x, double a, double b) {
  return std::sin(x[0]) + a * std::sin(x[1]) * std::sin(x[1]) +
         b * std::pow(x[2], 4) * std::sin(x[0]);
}

struct IshigamiIndices {
  double s1[3], st[3];
};

// Closed forms: V1 = (1 + b pi^4 / 5)^2 / 2, V2 = a^2 / 8, V3 = 0, V13 = b^2 pi^8 (1/18 - 1/50),
// V = V1 + V2 + V13.
IshigamiIndices AnalyticIshigami(double a, double b) {
  const double pi4 = std::pow(kPi, 4), pi8 = std::pow(kPi, 8);
  const double v1 = 0.5 * std::pow(1 + b * pi4 / 5, 2);
  const double v2 = a * a / 8;
  const double v13 = b * b * pi8 * (1.0 / 18 - 1.0 / 50);
  const double v = v1 + v2 + v13;
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

// The Ishigami outputs (a = 7, b = 0.1) at the A, B and AB points of a Saltelli design on
// [-pi, pi]^3.
struct SaltelliOutputs {
  std::vector<double> ya, yb;
  std::vector<std::vector<double>> yab = std::vector<std::vector<double>>(3);
};
SaltelliOutputs IshigamiOutputs(int n, SaltelliBase base, std::uint64_t seed) {
  Distribution d;
  d.min = -kPi;
  d.max = kPi;
  const Design design = MakeSaltelliDesign(n, {d, d, d}, base, seed);
  SaltelliOutputs o;
  for (std::size_t k = 0; k < design.size(); ++k) {
    const double y = Ishigami(design.values[k], 7.0, 0.1);
    const PointTag& t = design.tags[k];
    if (t.block == "A") o.ya.push_back(y);
    if (t.block == "B") o.yb.push_back(y);
    if (t.block == "AB") o.yab[static_cast<std::size_t>(t.factor)].push_back(y);
  }
  return o;
}

SobolResult RunIshigami(int n, SaltelliBase base) {
  const SaltelliOutputs o = IshigamiOutputs(n, base, 2024);
  return AnalyzeSobol(o.ya, o.yb, o.yab, 200, 0.95, 9);
}

TEST(Sobol, IshigamiIndicesWithSobolBase) {
  const IshigamiIndices ref = AnalyticIshigami(7.0, 0.1);
  // Published values for a = 7, b = 0.1 (Saltelli et al. 2008): S1 = 0.3139, 0.4424, 0; ST =
  // 0.5576, 0.4424, 0.2437.
  EXPECT_NEAR(ref.s1[0], 0.3139, 1e-4);
  EXPECT_NEAR(ref.st[2], 0.2437, 1e-4);
  const SobolResult r = RunIshigami(8192, SaltelliBase::kSobolSequence);
  ASSERT_EQ(r.factors.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const SobolIndices& f = r.factors[static_cast<std::size_t>(i)];
    EXPECT_NEAR(f.s1, ref.s1[i], 0.02) << "S1 of x" << i + 1;
    EXPECT_NEAR(f.st, ref.st[i], 0.02) << "ST of x" << i + 1;
    EXPECT_GT(f.s1_conf, 0.0);
    EXPECT_LT(f.s1_conf, 0.06);
    EXPECT_GT(f.st_conf, 0.0);
    EXPECT_LT(f.st_conf, 0.06);
    EXPECT_LE(f.s1_low, f.s1_high);
  }
  // Variance of the Ishigami output: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2.
  const double v = 49.0 / 8 + 0.1 * std::pow(kPi, 4) / 5 + 0.01 * std::pow(kPi, 8) / 18 + 0.5;
  EXPECT_NEAR(r.variance, v, 0.05 * v);
}

TEST(Sobol, IshigamiIndicesWithRandomBase) {
  const IshigamiIndices ref = AnalyticIshigami(7.0, 0.1);
  const SobolResult r = RunIshigami(8192, SaltelliBase::kRandom);
  for (int i = 0; i < 3; ++i) {
    const SobolIndices& f = r.factors[static_cast<std::size_t>(i)];
    EXPECT_NEAR(f.s1, ref.s1[i], 0.05) << "S1 of x" << i + 1;
    EXPECT_NEAR(f.st, ref.st[i], 0.05) << "ST of x" << i + 1;
    // The bootstrap interval covers the analytic value (3 half-widths: the test must not be flaky).
    EXPECT_LT(std::fabs(f.st - ref.st[i]), 3 * f.st_conf + 1e-3);
  }
}

TEST(Sobol, FirstOrderOnCentredOutputsMatchesTheFormulaOnAFixedDesign) {
  // Four base rows, two factors, outputs written out by hand; the indices computed here from the
  // formulas: f0 = mean of all 16 outputs, V = population variance of [f_A, f_B].
  const std::vector<double> ya = {1.0, 4.0, 2.5, 7.0}, yb = {3.0, 0.5, 6.0, 2.0};
  const std::vector<std::vector<double>> yab = {{2.0, 3.5, 2.0, 6.0}, {1.5, 4.5, 3.0, 5.0}};
  double all = 0;
  for (double y : ya) all += y;
  for (double y : yb) all += y;
  for (const auto& v : yab)
    for (double y : v) all += y;
  const double f0 = all / 16.0;
  const double mean_ab = (1.0 + 4.0 + 2.5 + 7.0 + 3.0 + 0.5 + 6.0 + 2.0) / 8.0;
  double v = 0;
  for (double y : {1.0, 4.0, 2.5, 7.0, 3.0, 0.5, 6.0, 2.0}) v += (y - mean_ab) * (y - mean_ab);
  v /= 8.0;
  const SobolResult r = AnalyzeSobol(ya, yb, yab, 0, 0.95, 1);
  EXPECT_NEAR(r.variance, v, 1e-12);
  for (std::size_t i = 0; i < 2; ++i) {
    double first = 0, total = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      first += (yb[j] - f0) * (yab[i][j] - ya[j]);
      total += (ya[j] - yab[i][j]) * (ya[j] - yab[i][j]);
    }
    EXPECT_NEAR(r.factors[i].s1, first / 4.0 / v, 1e-12) << i;
    EXPECT_NEAR(r.factors[i].st, total / 4.0 / (2.0 * v), 1e-12) << i;
  }
  // Shifting every output by a constant leaves the indices unchanged (the raw formula would not).
  auto shift = [](std::vector<double> y) {
    for (double& x : y) x += 1000.0;
    return y;
  };
  const SobolResult shifted =
      AnalyzeSobol(shift(ya), shift(yb), {shift(yab[0]), shift(yab[1])}, 0, 0.95, 1);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(shifted.factors[i].s1, r.factors[i].s1, 1e-9) << i;
    EXPECT_NEAR(shifted.factors[i].st, r.factors[i].st, 1e-9) << i;
  }
}

TEST(Sobol, CentredFirstOrderErrsLessThanTheRawFormulaOnIshigami) {
  // 40 random Saltelli designs of N = 128 on Ishigami (a = 7, b = 0.1): the RMS error of S1 against
  // the closed form, for the estimator here and for the raw formula mean f_B (f_ABi - f_A) / V
  // computed in the test.
  const IshigamiIndices ref = AnalyticIshigami(7.0, 0.1);
  double err_centred = 0, err_raw = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const auto [ya, yb, yab] = IshigamiOutputs(128, SaltelliBase::kRandom, seed);
    const SobolResult r = AnalyzeSobol(ya, yb, yab, 0, 0.95, 1);
    for (std::size_t i = 0; i < 3; ++i) {
      double raw = 0;
      for (std::size_t j = 0; j < ya.size(); ++j) raw += yb[j] * (yab[i][j] - ya[j]);
      raw /= static_cast<double>(ya.size()) * r.variance;
      err_centred += std::pow(r.factors[i].s1 - ref.s1[i], 2);
      err_raw += std::pow(raw - ref.s1[i], 2);
    }
  }
  EXPECT_LT(err_centred, 0.8 * err_raw) << "centred " << err_centred << " raw " << err_raw;
}

TEST(Sobol, ZeroVarianceOutputHasUndefinedIndices) {
  // An output that does not change (the direct calculation under a model coefficient) plus a
  // rounding-level wobble: no variance to apportion, so every index is NaN, not 0.
  std::vector<double> ya(16, 0.5), yb(16, 0.5);
  yb[3] = 0.5 + 1e-16;
  const std::vector<std::vector<double>> yab(2, std::vector<double>(16, 0.5));
  const SobolResult r = AnalyzeSobol(ya, yb, yab, 100, 0.95, 1);
  EXPECT_TRUE(r.zero_variance);
  for (const SobolIndices& f : r.factors) {
    EXPECT_TRUE(std::isnan(f.s1));
    EXPECT_TRUE(std::isnan(f.st));
    EXPECT_TRUE(std::isnan(f.s1_conf));
  }
  yb[3] = 0.6;  // a real difference
  EXPECT_FALSE(AnalyzeSobol(ya, yb, yab, 0, 0.95, 1).zero_variance);
}

TEST(Regression, OneFactorGivesPearsonAndSpearmanCorrelations) {
  // With one factor the SRC is the Pearson correlation and the PRCC the Spearman correlation of the
  // average ranks (ties included), both computed here by hand.
  const std::vector<double> x = {1, 2, 2, 4, 7, 8}, y = {0.5, 1.5, 1.0, 4.0, 3.0, 9.0};
  const std::vector<double> rx = {1, 2.5, 2.5, 4, 5, 6}, ry = {1, 3, 2, 5, 4, 6};
  auto pearson = [](const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ma += a[i] / static_cast<double>(a.size());
      mb += b[i] / static_cast<double>(b.size());
    }
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      sab += (a[i] - ma) * (b[i] - mb);
      saa += (a[i] - ma) * (a[i] - ma);
      sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
  };
  std::vector<std::vector<double>> xs;
  for (double v : x) xs.push_back({v});
  const RegressionResult r = AnalyzeRegression(xs, y, 1, 200, 0.95, 3);
  ASSERT_EQ(r.factors.size(), 1u);
  EXPECT_NEAR(r.factors[0].src, pearson(x, y), 1e-12);
  EXPECT_NEAR(r.r2, std::pow(pearson(x, y), 2), 1e-12);
  EXPECT_NEAR(r.factors[0].prcc, pearson(rx, ry), 1e-12);
  EXPECT_NEAR(r.r2_rank, std::pow(pearson(rx, ry), 2), 1e-12);
}

TEST(Regression, LinearAndMonotoneModelsOnALatinHypercube) {
  // y = 2 x1 + x2 (x3 inert) on U(0,1)^3: SRC = (2, 1, 0) / sqrt(5) and R^2 = 1.
  Distribution u01;
  const Design design = MakeLhsDesign(400, {u01, u01, u01}, 5);
  std::vector<double> y_linear, y_monotone;
  for (const auto& x : design.values) {
    y_linear.push_back(2 * x[0] + x[1]);
    y_monotone.push_back(std::exp(6 * x[0]) + 3 * x[1]);
  }
  const RegressionResult lin = AnalyzeRegression(design.values, y_linear, 3, 200, 0.95, 3);
  EXPECT_NEAR(lin.r2, 1.0, 1e-12);
  // Exactly SRC_i = b_i sd(x_i) / sd(y) with the sample's standard deviations (the sample's
  // chance correlation of x1 and x2 moves it from the population's 2 / sqrt(5)).
  auto sd = [](const std::vector<double>& v) {
    double m = 0, s2 = 0;
    for (double x : v) m += x / static_cast<double>(v.size());
    for (double x : v) s2 += (x - m) * (x - m);
    return std::sqrt(s2 / static_cast<double>(v.size()));
  };
  std::vector<double> x1, x2;
  for (const auto& x : design.values) {
    x1.push_back(x[0]);
    x2.push_back(x[1]);
  }
  EXPECT_NEAR(lin.factors[0].src, 2 * sd(x1) / sd(y_linear), 1e-9);
  EXPECT_NEAR(lin.factors[1].src, 1 * sd(x2) / sd(y_linear), 1e-9);
  EXPECT_NEAR(lin.factors[0].src, 2 / std::sqrt(5.0), 0.05);
  EXPECT_NEAR(lin.factors[2].src, 0.0, 1e-9);  // exactly 0 in a noiseless fit
  EXPECT_GT(lin.factors[0].prcc, 0.95);
  EXPECT_LT(std::fabs(lin.factors[2].prcc), 0.15);
  for (const auto& f : lin.factors) {
    EXPECT_LE(f.src_low, f.src + 1e-12);
    EXPECT_GE(f.src_high, f.src - 1e-12);
  }
  // A monotone, strongly nonlinear output: the linear summary explains less, the rank one more,
  // and the PRCC still ranks x1 first.
  const RegressionResult mono = AnalyzeRegression(design.values, y_monotone, 3, 100, 0.95, 3);
  EXPECT_LT(mono.r2, 0.9);
  EXPECT_GT(mono.r2_rank, mono.r2);
  EXPECT_GT(mono.factors[0].prcc, 0.95);
  EXPECT_GT(mono.factors[0].prcc, mono.factors[1].prcc);
  EXPECT_LT(std::fabs(mono.factors[2].prcc), 0.15);
  // Too few points for the factors: undefined, not a number made up.
  const RegressionResult few = AnalyzeRegression({{1, 2, 3}, {2, 1, 0}}, {1, 2}, 3, 10, 0.95, 3);
  EXPECT_TRUE(std::isnan(few.r2));
  EXPECT_TRUE(std::isnan(few.factors[0].src));
  // No point at all (every run of a metric failed): still one undefined entry per factor.
  const RegressionResult none = AnalyzeRegression({}, {}, 3, 10, 0.95, 3);
  ASSERT_EQ(none.factors.size(), 3u);
  EXPECT_TRUE(std::isnan(none.factors[2].prcc));
  EXPECT_TRUE(std::isnan(none.factors[2].prcc_low));
}

// y = 2 x1 + x2^2 + 0 x3 on [0, 1]^3: x1 linear (all effects 2, sigma 0), x2 nonlinear (effects
// 2 x + Delta vary), x3 inert (all effects 0).
TEST(Morris, LinearNonlinearAndInertFactors) {
  Distribution u01;
  const int p = 4;
  const Design d = MakeMorrisDesign(30, p, {u01, u01, u01}, 5);
  std::vector<double> y;
  for (const auto& x : d.values) y.push_back(2 * x[0] + x[1] * x[1]);
  const auto effects = MorrisElementaryEffects(d.tags, d.values, y, 3, MorrisDelta(p));
  ASSERT_EQ(effects.size(), 3u);
  for (const auto& e : effects) EXPECT_EQ(e.size(), 30u);
  const MorrisIndices m1 = MorrisFromEffects(effects[0], 100, 0.95, 1);
  const MorrisIndices m2 = MorrisFromEffects(effects[1], 100, 0.95, 1);
  const MorrisIndices m3 = MorrisFromEffects(effects[2], 100, 0.95, 1);
  EXPECT_NEAR(m1.mu, 2.0, 1e-12);
  EXPECT_NEAR(m1.mu_star, 2.0, 1e-12);
  EXPECT_NEAR(m1.sigma, 0.0, 1e-12);
  // Delta = 2/3 from base 0 or 1/3: effects 2/3 or 4/3, always positive.
  for (double e : effects[1]) {
    EXPECT_TRUE(std::fabs(e - 2.0 / 3) < 1e-12 || std::fabs(e - 4.0 / 3) < 1e-12) << e;
  }
  EXPECT_NEAR(m2.mu, m2.mu_star, 1e-12);
  EXPECT_GT(m2.sigma, 0.2);
  EXPECT_GT(m2.mu_star, 0.6);
  EXPECT_LT(m2.mu_star, 1.4);
  EXPECT_EQ(m3.mu_star, 0.0);
  EXPECT_EQ(m3.sigma, 0.0);
  // A failed point removes the two effects that touch it, nothing else.
  y[2] = std::nan("");  // step 2 of trajectory 0: the effects of steps 2 and 3
  const auto fewer = MorrisElementaryEffects(d.tags, d.values, y, 3, MorrisDelta(p));
  std::size_t total = 0;
  for (const auto& e : fewer) total += e.size();
  EXPECT_EQ(total, 90u - 2u);
}

}  // namespace
}  // namespace aerosens::sweeps
