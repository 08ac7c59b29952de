// AMAE (docs/method.md §7) against a brute-force reference that recomputes both trailing means from the
// raw samples at every step, and the properties of its weights.
#include "core/estimation/amae.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/math/random.h"

namespace aerosens {
namespace {

double BruteMean(const std::vector<double>& x, std::size_t end, std::size_t window) {
  const std::size_t begin = end >= window ? end - window : 0;
  double s = 0.0;
  for (std::size_t i = begin; i < end; ++i) s += x[i];
  return s / static_cast<double>(end - begin);
}

TEST(Amae, EqualsBruteForceWindowedMeans) {
  AmaeOptions o;
  o.long_window_s = 3.0;
  o.short_window_s = 0.5;
  o.threshold_m_s = 0.3;
  o.gain_per_m_s = 2.0;
  o.weight_long = 0.5;
  o.weight_short = 0.3;
  o.weight_raw = 0.2;
  const double dt = 0.01;
  // A random walk with steps and a ramp: both regimes of the weights occur.
  Rng rng(7, "amae-test");
  std::vector<double> x;
  double v = 5.0;
  for (int i = 0; i < 4000; ++i) {
    v += 0.05 * rng.Gaussian() + (i == 1500 ? 2.0 : 0.0) + (i > 2500 && i < 3000 ? 0.004 : 0.0);
    x.push_back(v);
  }
  AmaeChannel amae(o, dt);
  const std::size_t n1 = 300, n2 = 50;
  bool saw_long = false, saw_short = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double out = amae.Step(x[i]);
    const double y1 = BruteMean(x, i + 1, n1);
    const double y2 = BruteMean(x, i + 1, n2);
    const double c = std::clamp(o.gain_per_m_s * (o.threshold_m_s - std::abs(y1 - y2)),
                                -o.weight_long, o.weight_short);
    const double ref = (o.weight_long + c) * y1 + (o.weight_short - c) * y2 + o.weight_raw * x[i];
    ASSERT_NEAR(out, ref, 1e-11) << "sample " << i;
    saw_long |= c == o.weight_short;
    saw_short |= c == -o.weight_long;
  }
  EXPECT_TRUE(saw_long);
  EXPECT_TRUE(saw_short);
}

TEST(Amae, WeightsSumToOneAndStayInRange) {
  AmaeOptions o;  // defaults
  for (double diff = 0.0; diff < 5.0; diff += 0.01) {
    const AmaeWeights w = ComputeAmaeWeights(o, 3.0 + diff, 3.0);
    EXPECT_NEAR(w.w_long + w.w_short + w.w_raw, 1.0, 1e-15);
    EXPECT_GE(w.w_long, 0.0);
    EXPECT_GE(w.w_short, 0.0);
    EXPECT_LE(w.w_long, 1.0 - o.weight_raw + 1e-15);
    EXPECT_LE(w.w_short, 1.0 - o.weight_raw + 1e-15);
    EXPECT_EQ(w.w_raw, o.weight_raw);
  }
  // Agreement favours the long window, strong disagreement the short one (docs/method.md §7).
  const AmaeWeights agree = ComputeAmaeWeights(o, 3.0, 3.0);
  EXPECT_NEAR(agree.w_long, o.weight_long + o.weight_short, 1e-15);
  EXPECT_NEAR(agree.w_short, 0.0, 1e-15);
  const AmaeWeights disagree = ComputeAmaeWeights(o, 3.0, 8.0);
  EXPECT_NEAR(disagree.w_long, 0.0, 1e-15);
  EXPECT_NEAR(disagree.w_short, o.weight_long + o.weight_short, 1e-15);
}

TEST(Amae, ConstantInputPassesThrough) {
  AmaeWind amae(AmaeOptions{}, 0.01);
  Vec3d out;
  for (int i = 0; i < 3000; ++i) out = amae.Step(Vec3d(5.0, -2.5, -1.0));
  EXPECT_NEAR(out(0), 5.0, 1e-12);
  EXPECT_NEAR(out(1), -2.5, 1e-12);
  EXPECT_NEAR(out(2), -1.0, 1e-12);
}

TEST(TrailingMean, RunningSumDoesNotDriftOverLongRuns) {
  // Values with a large offset and small fluctuations stress the add/subtract running sum.
  TrailingMean mean(1000);
  Rng rng(3, "drift");
  std::vector<double> last(1000);
  for (int i = 0; i < 3000000; ++i) {
    const double v = 1e6 + rng.Gaussian();
    mean.Push(v);
    last[static_cast<std::size_t>(i % 1000)] = v;
  }
  double exact = 0.0;
  for (double v : last) exact += v - 1e6;
  exact = exact / 1000.0 + 1e6;
  EXPECT_NEAR(mean.mean(), exact, 1e-9);
  EXPECT_EQ(mean.count(), 1000);
}

TEST(Amae, WindowLengthsInSamples) {
  EXPECT_EQ(AmaeWindowSamples(15.0, 0.01), 1500);
  EXPECT_EQ(AmaeWindowSamples(1.0, 0.01), 100);
  EXPECT_EQ(AmaeWindowSamples(0.001, 0.01), 1);
}

}  // namespace
}  // namespace aerosens
