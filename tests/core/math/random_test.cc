// Random streams (core/math/random.h) against independent references: the ziggurat constants of
// Marsaglia & Tsang (J. Stat. Software 5(8), 2000: r = 3.6541528853610088, v = 0.00492867323399
// for 256 layers), and the standard normal distribution through its CDF (Kolmogorov-Smirnov and
// chi-square tests), moments and tail probabilities; plus determinism per (seed, stream).
#include "core/math/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace aerosens {
namespace {

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

std::vector<double> Draw(std::uint64_t seed, const char* stream, std::size_t n) {
  Rng rng(seed, stream);
  std::vector<double> x(n);
  for (double& v : x) v = rng.Gaussian();
  return x;
}

TEST(GaussianTables, MatchMarsagliaTsangAndHaveEqualLayers) {
  const GaussianTables& z = GetGaussianTables();
  EXPECT_NEAR(z.r, 3.6541528853610088, 1e-12);
  EXPECT_NEAR(z.v, 0.00492867323399, 5e-14);  // published to 12 significant digits
  // Every layer i >= 1 is the rectangle [0, x_i] x [f(x_i), f(x_{i+1})] of area v.
  for (int i = 1; i < GaussianTables::kLayers; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double width = z.scaled_width[k] * 0x1.0p53;
    EXPECT_NEAR(width * (z.f_at[k + 1] - z.f_at[k]), z.v, 1e-9 * z.v) << "layer " << i;
    EXPECT_NEAR(z.f_at[k], std::exp(-0.5 * width * width), 1e-15) << "layer " << i;
    EXPECT_LT(z.inner[k], width) << "layer " << i;
  }
  EXPECT_EQ(z.inner.back(), 0.0);
  EXPECT_EQ(z.f_at.back(), 1.0);
  // Layer 0: rectangle [0, r] x [0, f(r)] plus the tail, area v.
  const double tail = std::sqrt(std::acos(-1.0) / 2.0) * std::erfc(z.r / std::sqrt(2.0));
  EXPECT_NEAR(z.r * std::exp(-0.5 * z.r * z.r) + tail, z.v, 1e-15);
}

TEST(Gaussian, MomentsAndSerialCorrelationAreStandardNormal) {
  const std::size_t n = 4000000;
  const std::vector<double> x = Draw(11, "moments", n);
  double s1 = 0.0, s2 = 0.0, s4 = 0.0, lag1 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s1 += x[i];
    s2 += x[i] * x[i];
    s4 += x[i] * x[i] * x[i] * x[i];
    if (i > 0) lag1 += x[i] * x[i - 1];
  }
  const double nd = static_cast<double>(n);
  // Tolerances: 5 standard errors (mean 1/sqrt(n), variance sqrt(2/n), 4th moment sqrt(96/n),
  // lag-1 product 1/sqrt(n)).
  EXPECT_NEAR(s1 / nd, 0.0, 5.0 / std::sqrt(nd));
  EXPECT_NEAR(s2 / nd, 1.0, 5.0 * std::sqrt(2.0 / nd));
  EXPECT_NEAR(s4 / nd, 3.0, 5.0 * std::sqrt(96.0 / nd));
  EXPECT_NEAR(lag1 / nd, 0.0, 5.0 / std::sqrt(nd));
}

TEST(Gaussian, PassesKolmogorovSmirnovAgainstTheNormalCdf) {
  const std::size_t n = 2000000;
  std::vector<double> x = Draw(12, "ks", n);
  std::sort(x.begin(), x.end());
  double d = 0.0;
  const double nd = static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = NormalCdf(x[i]);
    d = std::max({d, f - static_cast<double>(i) / nd, static_cast<double>(i + 1) / nd - f});
  }
  // Critical value of the KS statistic at the 0.1 % level: 1.95 / sqrt(n).
  EXPECT_LT(d, 1.95 / std::sqrt(nd));
}

// The ziggurat written as one loop from the public draws (NextU64, Uniform) and tables, as Gaussian
// was before its rectangle test was split from the rare steps: the same algorithm, for the draws.
double ReferenceGaussian(Rng* rng) {
  const GaussianTables& z = GetGaussianTables();
  for (;;) {
    const std::uint64_t bits = rng->NextU64();
    const auto layer = static_cast<std::size_t>(bits & 0xFF);
    const double x = static_cast<double>(bits >> 11) * z.scaled_width[layer];
    const double sign = (bits & 0x100) != 0 ? -1.0 : 1.0;
    if (x < z.inner[layer]) return sign * x;
    if (layer == 0) {
      for (;;) {
        const double e1 = -std::log(1.0 - rng->Uniform()) / z.r;
        const double e2 = -std::log(1.0 - rng->Uniform());
        if (e2 + e2 > e1 * e1) return sign * (z.r + e1);
      }
    }
    const double y = z.f_at[layer] + rng->Uniform() * (z.f_at[layer + 1] - z.f_at[layer]);
    if (y < std::exp(-0.5 * x * x)) return sign * x;
  }
}

// A seed keeps its Gaussian draws bit for bit (the turbulence and sensor noise of every seeded
// flight): 4 million draws, among them about 1,000 tail samples and 40,000 wedge steps.
TEST(Gaussian, DrawsTheReferenceZigguratSequenceBitForBit) {
  Rng rng(21, "sequence");
  Rng reference(21, "sequence");
  for (int i = 0; i < 4000000; ++i) {
    const double got = rng.Gaussian();
    const double want = ReferenceGaussian(&reference);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want)) << i;
  }
}

TEST(Gaussian, HistogramAndTailsMatchTheNormalDistribution) {
  // Bins of 0.25 on [-4, 4] plus the two tails beyond 4; 20 million samples reach far into the
  // ziggurat's tail (beyond r = 3.654) and wedges.
  const std::int64_t n = 20000000;
  constexpr int kBins = 32;
  const double lo = -4.0, width = 0.25;
  std::vector<std::int64_t> count(kBins + 2, 0);
  std::int64_t beyond_r = 0, beyond_5 = 0;
  Rng rng(13, "histogram");
  const double r = GetGaussianTables().r;
  for (std::int64_t i = 0; i < n; ++i) {
    const double x = rng.Gaussian();
    const int b = x < lo ? 0 : std::min(kBins + 1, 1 + static_cast<int>((x - lo) / width));
    ++count[static_cast<std::size_t>(b)];
    if (std::abs(x) > r) ++beyond_r;
    if (std::abs(x) > 5.0) ++beyond_5;
  }
  const double nd = static_cast<double>(n);
  double chi2 = 0.0;
  for (int b = 0; b < kBins + 2; ++b) {
    const double a = b == 0 ? -INFINITY : lo + (b - 1) * width;
    const double c = b == kBins + 1 ? INFINITY : lo + b * width;
    const double expected = nd * (NormalCdf(c) - NormalCdf(a));
    const double diff = static_cast<double>(count[static_cast<std::size_t>(b)]) - expected;
    chi2 += diff * diff / expected;
  }
  // 33 degrees of freedom: the 0.1 % critical value is 63.9.
  EXPECT_LT(chi2, 63.9);
  // P(|x| > r) = erfc(r / sqrt 2) = 2.58e-4 and P(|x| > 5) = 5.73e-7: within 5 Poisson sigmas.
  const double p_r = std::erfc(r / std::sqrt(2.0)) * nd;
  EXPECT_NEAR(static_cast<double>(beyond_r), p_r, 5.0 * std::sqrt(p_r));
  const double p_5 = std::erfc(5.0 / std::sqrt(2.0)) * nd;
  EXPECT_NEAR(static_cast<double>(beyond_5), p_5, 5.0 * std::sqrt(p_5));
}

TEST(Rng, StreamsAreDeterministicPerSeedAndName) {
  EXPECT_EQ(Draw(5, "a", 1000), Draw(5, "a", 1000));
  EXPECT_NE(Draw(5, "a", 1000), Draw(6, "a", 1000));
  EXPECT_NE(Draw(5, "a", 1000), Draw(5, "b", 1000));
  Rng u(5, "uniform");
  double sum = 0.0, lo = 1.0, hi = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = u.Uniform();
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / 100000.0, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / 100000.0));
}

}  // namespace
}  // namespace aerosens
