// The batch-means consistency test against series whose statistics are known in closed form.
#include "core/estimation/nis_consistency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/math/random.h"

namespace aerosens {
namespace {

constexpr int kAirspeed = static_cast<int>(EkfSensor::kAirspeed);
constexpr int kAccel = static_cast<int>(EkfSensor::kAccel);

// n steps at 100 Hz; the airspeed group's NIS is y^2 for an AR(1) innovation y with coefficient phi
// and unit stationary variance, scaled by `scale` (E[NIS] = scale); the other groups are not fused.
struct Series {
  std::vector<double> t;
  std::array<std::vector<double>, kNumEkfSensors> nis;
};
Series Ar1Nis(std::size_t n, double phi, double scale, std::uint64_t seed) {
  Series s;
  Rng rng(seed, "nis");
  double y = rng.Gaussian();
  const double drive = std::sqrt(1.0 - phi * phi);
  for (auto& v : s.nis) v.assign(n, std::nan(""));
  for (std::size_t k = 0; k < n; ++k) {
    s.t.push_back(0.01 * static_cast<double>(k));
    y = phi * y + drive * rng.Gaussian();
    s.nis[kAirspeed][k] = scale * y * y;
  }
  return s;
}

TEST(NisConsistency, WhiteChiSquareIsConsistent) {
  const Series s = Ar1Nis(20000, 0.0, 1.0, 1);
  const NisConsistency c = AssessNisConsistency(s.t, s.nis, 0.0, {});
  EXPECT_NEAR(c.ratio[kAirspeed], 1.0, 0.05);
  // Var(chi2_1) = 2, so the standard error of the mean of 20,000 is sqrt(2 / 20000) = 0.01.
  EXPECT_NEAR(c.ratio_se[kAirspeed], 0.01, 0.004);
  EXPECT_EQ(c.verdict, "ok");
  EXPECT_TRUE(std::isnan(c.ratio[kAccel]));  // never fused
}

TEST(NisConsistency, BatchMeansSeeTheAutocorrelation) {
  // y AR(1) with phi: y^2 has autocorrelation phi^(2 lag), so the variance of the mean of n is
  // 2 / n * (1 + phi^2) / (1 - phi^2). With phi = 0.99 (a 1 s correlation time at 100 Hz) that is
  // about 10 times the white-noise standard error; a chi-square with n samples would be wrong by
  // as much. Averaged over seeds to tame the batch estimate's own noise.
  const double phi = 0.99, n = 40000;
  const double expected = std::sqrt(2.0 / n * (1 + phi * phi) / (1 - phi * phi));
  double se = 0.0;
  int ok = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Series s = Ar1Nis(static_cast<std::size_t>(n), phi, 1.0, seed);
    const NisConsistency c = AssessNisConsistency(s.t, s.nis, 0.0, {});
    se += c.ratio_se[kAirspeed] / 20.0;
    ok += c.verdict == "ok";
  }
  EXPECT_NEAR(se, expected, 0.25 * expected);
  EXPECT_EQ(ok, 20);  // a consistent but correlated filter is not flagged
}

TEST(NisConsistency, ExcessIsFlaggedAndADeficitIsNot) {
  const Series high = Ar1Nis(20000, 0.9, 1.5, 3);
  const NisConsistency c = AssessNisConsistency(high.t, high.nis, 0.0, {});
  EXPECT_TRUE(c.inconsistent[kAirspeed]);
  EXPECT_EQ(c.verdict, "inconsistent: airspeed");
  // A conservative filter (NIS below its expected value) is not a model error.
  const Series low = Ar1Nis(20000, 0.9, 0.5, 3);
  EXPECT_EQ(AssessNisConsistency(low.t, low.nis, 0.0, {}).verdict, "ok");
  // An excess smaller than min_excess is not flagged however many samples back it.
  const Series small = Ar1Nis(200000, 0.0, 1.05, 4);
  EXPECT_EQ(AssessNisConsistency(small.t, small.nis, 0.0, {}).verdict, "ok");
  NisConsistencyOptions strict;
  strict.min_excess = 0.0;
  EXPECT_EQ(AssessNisConsistency(small.t, small.nis, 0.0, strict).verdict,
            "inconsistent: airspeed");
}

TEST(NisConsistency, StartTimeAndNoData) {
  Series s = Ar1Nis(4000, 0.0, 1.0, 5);
  for (std::size_t k = 0; k < 1000; ++k) s.nis[kAirspeed][k] = 100.0;  // the first 10 s diverge
  // From t = 0 the transient dominates the mean (its few batches also widen the standard error).
  EXPECT_GT(AssessNisConsistency(s.t, s.nis, 0.0, {}).ratio[kAirspeed], 20.0);
  const NisConsistency settled = AssessNisConsistency(s.t, s.nis, 10.0, {});
  EXPECT_NEAR(settled.ratio[kAirspeed], 1.0, 0.1);
  EXPECT_EQ(settled.verdict, "ok");
  EXPECT_EQ(AssessNisConsistency(s.t, s.nis, 1000.0, {}).verdict, "no_data");
}

TEST(NisConsistency, WindowedRatioEqualsTheBruteForceMean) {
  const Series s = Ar1Nis(3000, 0.5, 1.0, 6);
  std::vector<double> nis = s.nis[kAirspeed];
  for (std::size_t k = 0; k < nis.size(); k += 7) nis[k] = std::nan("");  // missed fusions
  std::vector<double> w;
  WindowedNisRatio(s.t, nis, 1, 2.0, &w);
  ASSERT_EQ(w.size(), s.t.size());
  for (std::size_t k = 0; k < s.t.size(); k += 97) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t j = 0; j <= k; ++j) {
      if (s.t[j] > s.t[k] - 2.0 && std::isfinite(nis[j])) {
        sum += nis[j];
        ++n;
      }
    }
    if (n == 0) {
      EXPECT_TRUE(std::isnan(w[k]));
    } else {
      EXPECT_NEAR(w[k], sum / n, 1e-9) << k;
    }
  }
}

}  // namespace
}  // namespace aerosens
