// Wind metrics on hand-made series whose errors are known in closed form.
#include "core/metrics/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/error.h"
#include "core/math/types.h"

namespace aerosens {
namespace {

// Truth at 10 Hz for 30 s: total wind (3, 4, -1) plus `gust` on north, profile (3, 4, -1).
TruthStream Truth(double gust_n = 0.0) {
  TruthStream t;
  for (int k = 0; k <= 300; ++k) {
    t.t.push_back(0.1 * k);
    t.wn.push_back(3.0 + gust_n);
    t.we.push_back(4.0);
    t.wd.push_back(-1.0);
    t.wn_profile.push_back(3.0);
    t.we_profile.push_back(4.0);
    t.wd_profile.push_back(-1.0);
    t.alpha.push_back(2.0 * kDegToRad);
    t.cl.push_back(0.3);
    t.cd.push_back(0.03);
  }
  return t;
}

EstimateSeries Constant(double wn, double we, double wd, double dt = 0.1, double t_end = 30.0) {
  EstimateSeries s;
  for (int k = 0; k * dt <= t_end + 1e-9; ++k) {
    s.t.push_back(k * dt);
    s.wn.push_back(wn);
    s.we.push_back(we);
    s.wd.push_back(wd);
    s.alpha.push_back(2.5 * kDegToRad);
    s.cl.push_back(0.31);
    s.cd.push_back(0.029);
    s.airspeed.push_back(16.8);
    s.beta.push_back(0.0);
  }
  return s;
}

TEST(Metrics, ConstantOffsetsGiveClosedFormErrors) {
  const WindMetrics m =
      ComputeWindMetrics(Constant(3.1, 4.0, -0.8), Truth(), 0.0, MetricsOptions{});
  ASSERT_EQ(m.status, "ok");
  EXPECT_NEAR(m.rmse_hspeed, std::hypot(3.1, 4.0) - 5.0, 1e-12);
  EXPECT_NEAR(m.rmse_hdir_deg, std::abs(std::atan2(4.0, 3.1) - std::atan2(4.0, 3.0)) * kRadToDeg,
              1e-10);
  EXPECT_NEAR(m.rmse_vertical, 0.2, 1e-12);
  EXPECT_NEAR(m.bias_wn, 0.1, 1e-12);
  EXPECT_NEAR(m.bias_we, 0.0, 1e-12);
  EXPECT_NEAR(m.bias_wd, 0.2, 1e-12);
  EXPECT_NEAR(m.rmse_wn, 0.1, 1e-12);
  EXPECT_NEAR(m.rmse_we, 0.0, 1e-12);
  EXPECT_NEAR(m.rmse_wd, 0.2, 1e-12);
  EXPECT_NEAR(m.rmse_wind_vector, std::hypot(0.1, 0.2), 1e-12);
  EXPECT_NEAR(m.rmse_wind_vector_all, std::hypot(0.1, 0.2), 1e-12);
  EXPECT_NEAR(m.mean_alpha_deg, 2.5, 1e-12);
  EXPECT_NEAR(m.true_mean_alpha_deg, 2.0, 1e-12);
  EXPECT_NEAR(m.mean_CL, 0.31, 1e-12);
  EXPECT_NEAR(m.true_mean_CD, 0.03, 1e-12);
  EXPECT_EQ(m.samples, 201);  // t = 10.0 ... 30.0 at 10 Hz
  EXPECT_EQ(m.samples_all, 301);
}

TEST(Metrics, ProfileAndTotalWindAreSeparate) {
  // The estimate follows the total wind exactly; against the profile it is off by the gust.
  const TruthStream truth = Truth(0.5);
  const WindMetrics m = ComputeWindMetrics(Constant(3.5, 4.0, -1.0), truth, 0.0, MetricsOptions{});
  EXPECT_NEAR(m.rmse_hspeed, 0.0, 1e-12);
  EXPECT_NEAR(m.rmse_vertical, 0.0, 1e-12);
  EXPECT_NEAR(m.rmse_profile_hspeed, std::hypot(3.5, 4.0) - 5.0, 1e-12);
  EXPECT_NEAR(m.rmse_profile_vertical, 0.0, 1e-12);
  EXPECT_NEAR(m.rmse_wind_vector, 0.0, 1e-12);
  EXPECT_NEAR(m.rmse_profile_wind_vector, 0.5, 1e-12);
  EXPECT_NEAR(m.rmse_profile_wind_vector_all, 0.5, 1e-12);
}

TEST(Metrics, LiftErrorShareIsTheAlphaChangeOverTheCL0Error) {
  // CL0 is 0.05 too high in the estimator's model (CLalpha 4): if alpha took all of it, it would be
  // 0.05 / 4 rad lower than the truth; half of that gives a share of 0.5.
  Aircraft model;
  model.params[kCL0] = 0.1;
  model.params[kCLalpha] = 4.0;
  std::array<double, kNumParams> truth;
  truth.fill(std::nan(""));
  truth[kCL0] = 0.05;
  WindMetrics m;
  m.true_mean_alpha_deg = 3.0;
  m.mean_alpha_deg = 3.0 - 0.5 * 0.05 / 4.0 * kRadToDeg;
  m.lift_error_alpha_share = std::nan("");
  SetLiftErrorShare(truth, model, &m);
  EXPECT_NEAR(m.lift_error_alpha_share, 0.5, 1e-12);
  // No CL0 error, or no truth model: undefined.
  truth[kCL0] = 0.1;
  m.lift_error_alpha_share = std::nan("");
  SetLiftErrorShare(truth, model, &m);
  EXPECT_TRUE(std::isnan(m.lift_error_alpha_share));
}

TEST(Metrics, WindVectorErrorSeesADirectionErrorThatTheSpeedHides) {
  // The estimate has the true speed (5 m/s) but points 100 degrees off: the speed RMSE is zero, the
  // vector error is the chord 2 * 5 * sin(50 deg), and each component's RMSE is its own offset.
  const double dir = std::atan2(4.0, 3.0) + 100.0 * kDegToRad;
  const double wn = 5.0 * std::cos(dir), we = 5.0 * std::sin(dir);
  const WindMetrics m = ComputeWindMetrics(Constant(wn, we, -1.0), Truth(), 0.0, MetricsOptions{});
  EXPECT_NEAR(m.rmse_hspeed, 0.0, 1e-12);
  EXPECT_NEAR(m.rmse_hdir_deg, 100.0, 1e-9);
  EXPECT_NEAR(m.rmse_wind_vector, 10.0 * std::sin(50.0 * kDegToRad), 1e-12);
  EXPECT_NEAR(m.rmse_wn, std::abs(wn - 3.0), 1e-12);
  EXPECT_NEAR(m.rmse_we, std::abs(we - 4.0), 1e-12);
  EXPECT_NEAR(m.rmse_wd, 0.0, 1e-12);
}

TEST(Metrics, DirectionErrorIsWrapped) {
  TruthStream truth = Truth();
  for (std::size_t i = 0; i < truth.size(); ++i) {  // wind towards 179 deg
    truth.wn[i] = 5.0 * std::cos(179.0 * kDegToRad);
    truth.we[i] = 5.0 * std::sin(179.0 * kDegToRad);
  }
  const EstimateSeries est =
      Constant(5.0 * std::cos(-179.0 * kDegToRad), 5.0 * std::sin(-179.0 * kDegToRad), -1.0);
  const WindMetrics m = ComputeWindMetrics(est, truth, 0.0, MetricsOptions{});
  EXPECT_NEAR(m.rmse_hdir_deg, 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(WrapDeg180(181.0), -179.0);
  EXPECT_DOUBLE_EQ(WrapDeg180(-180.0), 180.0);
  EXPECT_DOUBLE_EQ(WrapDeg180(540.0), 180.0);
}

TEST(Metrics, SettlingTimeExcludesTheStart) {
  EstimateSeries est = Constant(3.0, 4.0, -1.0);
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (est.t[i] < 5.0 - 1e-9) est.wd[i] = 1.0;  // 2 m/s off during the first 5 s (50 samples)
  }
  MetricsOptions o;
  o.settling_time_s = 5.0;
  const WindMetrics m = ComputeWindMetrics(est, Truth(), 0.0, o);
  EXPECT_NEAR(m.rmse_vertical, 0.0, 1e-12);
  EXPECT_NEAR(m.rmse_vertical_all, 2.0 * std::sqrt(50.0 / 301.0), 1e-12);
  // Settling is counted from t0, the start of the log.
  const WindMetrics shifted = ComputeWindMetrics(est, Truth(), -5.0, o);
  EXPECT_NEAR(shifted.rmse_vertical, 2.0 * std::sqrt(50.0 / 301.0), 1e-12);
}

TEST(Metrics, TruthIsInterpolatedAtEstimateTimes) {
  TruthStream truth = Truth();
  for (std::size_t i = 0; i < truth.size(); ++i)
    truth.wd[i] = -1.0 + 0.1 * truth.t[i];  // linear in t
  EstimateSeries est = Constant(3.0, 4.0, 0.0, 0.013, 29.9);
  for (std::size_t i = 0; i < est.size(); ++i) est.wd[i] = -1.0 + 0.1 * est.t[i];
  const WindMetrics m = ComputeWindMetrics(est, truth, 0.0, MetricsOptions{});
  EXPECT_LT(m.rmse_vertical, 1e-12);
  EXPECT_GT(m.samples, 1500);
}

TEST(Metrics, NonOkSeriesAndNonFiniteSamples) {
  EstimateSeries diverged = Constant(3.0, 4.0, -1.0);
  diverged.status = "diverged";
  diverged.reason = "non-finite state at step 12";
  const WindMetrics d = ComputeWindMetrics(diverged, Truth(), 0.0, MetricsOptions{});
  EXPECT_EQ(d.status, "diverged");
  EXPECT_EQ(d.reason, "non-finite state at step 12");
  EXPECT_TRUE(std::isnan(d.rmse_hspeed));
  EXPECT_TRUE(std::isnan(d.mean_CD));

  EstimateSeries gaps = Constant(3.0, 4.0, -1.0);
  gaps.wn[150] = std::numeric_limits<double>::quiet_NaN();
  const WindMetrics g = ComputeWindMetrics(gaps, Truth(), 0.0, MetricsOptions{});
  EXPECT_EQ(g.samples, 200);
  EXPECT_NEAR(g.rmse_hspeed, 0.0, 1e-12);

  const WindMetrics none =
      ComputeWindMetrics(Constant(3.0, 4.0, -1.0, 0.1, 5.0), Truth(), 0.0, MetricsOptions{});
  EXPECT_EQ(none.status, "no_data");
  EXPECT_THROW(ComputeWindMetrics(gaps, TruthStream{}, 0.0, MetricsOptions{}), InputError);
}

TEST(Metrics, RmseHelper) {
  EXPECT_DOUBLE_EQ(Rmse({3.0, 4.0}), std::sqrt(12.5));
  EXPECT_TRUE(std::isnan(Rmse({})));
}

}  // namespace
}  // namespace aerosens
