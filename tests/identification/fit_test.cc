// The fit on synthetic data generated directly from the model (synthetic_data.h): recovery of known
// coefficients and wind within 3 standard errors; standard errors against the analytic covariance
// of the equivalent linear least-squares problem and against a Monte-Carlo spread; the
// coloured-residual correction against the Monte-Carlo spread under AR(1) noise; detection of a
// designed rank deficiency and of the level-flight CL0 / CLalpha / vertical-wind collinearity.
#include "identification/fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/aircraft/parameters.h"
#include "core/common/error.h"
#include "identification/identifiability.h"
#include "tests/identification/synthetic_data.h"

namespace aerosens::identification {
namespace {

using testing::MakeSyntheticData;
using testing::SyntheticOptions;

Aircraft Truth() { return LoadAircraft(testing::AircraftConfigPath("study_flying_wing.yaml")); }

Aircraft WrongPrior() {
  Aircraft a = Truth();
  a.params[kCL0] += 0.10;
  a.params[kCLalpha] -= 1.0;
  a.params[kCD0] += 0.008;
  return a;
}

// Only the lift coefficients wrong (for fits that keep the drag at the prior).
Aircraft LiftWrongPrior() {
  Aircraft a = Truth();
  a.params[kCL0] += 0.10;
  a.params[kCLalpha] -= 1.0;
  return a;
}

FitOptions BaseOptions() {
  FitOptions o;
  o.free_params = {kCL0, kCLalpha, kCD0};
  o.wind.model = WindModel::kConstant;
  o.validation_fraction = 0.0;
  o.solver.progress = false;
  return o;
}

const Vec3d kWind(5.0, 5.0, -1.0);

TEST(Fit, RecoversCoefficientsAndConstantWindWithinThreeSigma) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  FitOptions o = BaseOptions();
  o.free_params = {kCL0, kCLalpha, kCLde, kCD0, kCDalpha, kTp};
  const FitResult r = FitAerodynamicModel(data, nullptr, WrongPrior(), o, &truth, nullptr);
  ASSERT_EQ(r.quantities.size(), 9u);
  for (const auto& q : r.quantities) {
    ASSERT_TRUE(std::isfinite(q.truth)) << q.name;
    EXPECT_GT(q.std_error, 0.0) << q.name;
    EXPECT_LT(std::abs(q.estimate - q.truth), 3.0 * q.std_error)
        << q.name << " est " << q.estimate << " truth " << q.truth << " se " << q.std_error;
  }
  // Tight enough to be useful (the data are rich): absolute accuracy of the headline coefficients.
  EXPECT_LT(r.Find("CL0")->std_error, 0.005);
  EXPECT_LT(r.Find("CLalpha")->std_error, 0.05);
  EXPECT_LT(r.Find("CD0")->std_error, 0.002);
  EXPECT_NEAR(r.residual_variance, 1.0, 0.15);
  EXPECT_FALSE(r.rank_deficient);
  EXPECT_EQ(r.covariance_method, "SPARSE_QR");
  // The lift channel is explained (a_y is mostly noise: its R^2 and U are not judged).
  for (const auto& st : r.fit_stats) {
    if (st.channel == kChAz) {
      EXPECT_GT(st.r_squared, 0.9);
      EXPECT_LT(st.theil_u, 0.05);
    }
  }
  // The fitted aircraft carries the estimates, the rest of the prior unchanged.
  EXPECT_DOUBLE_EQ(r.fitted.params[kCL0], r.Find("CL0")->estimate);
  EXPECT_DOUBLE_EQ(r.fitted.params[kCmde], truth.params[kCmde]);
}

TEST(Fit, RecoversPiecewiseLinearWindAndBiases) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  // 100 s at 64 Hz (exact binary times): the fit gets 0..80 s, knots every 10 s land on the ramp
  // corners.
  so.dt_s = 1.0 / 64.0;
  so.samples = 6401;
  // Ramp of the docs/method.md linear scenario shape between 20 s and 60 s.
  const auto wind = [](double t) {
    const double s = std::clamp((t - 20.0) / 40.0, 0.0, 1.0);
    return Vec3d(2.0 + 6.0 * s, 2.0 + 3.0 * s, -1.0 - 1.5 * s);
  };
  FitData data = MakeSyntheticData(truth, so, wind);
  const Vec3d accel_bias(0.05, -0.03, 0.08);
  for (auto& s : data.samples) {
    s.specific_force_body += accel_bias;
    s.airspeed_m_s *= 1.04;
  }
  FitOptions o = BaseOptions();
  o.wind.model = WindModel::kPiecewiseLinear;
  o.wind.segment_s = 10.0;
  o.biases.accel_axes = {true, true, true};
  o.biases.airspeed_scale = true;
  o.validation_fraction = 0.2;
  FitData fit, val;
  SplitFitData(data, 0.2, &fit, &val);
  const FitResult r = FitAerodynamicModel(fit, &val, WrongPrior(), o, &truth, nullptr);
  for (const char* name : {"CL0", "CLalpha", "CD0", "wind_n", "wind_e", "wind_d"}) {
    const auto* q = r.Find(name);
    ASSERT_NE(q, nullptr) << name;
    EXPECT_LT(std::abs(q->estimate - q->truth), 3.0 * q->std_error)
        << name << " est " << q->estimate << " truth " << q->truth;
  }
  EXPECT_NEAR(r.Find("accel_bias_x")->estimate, accel_bias(0),
              3.0 * r.Find("accel_bias_x")->std_error);
  EXPECT_NEAR(r.Find("accel_bias_z")->estimate, accel_bias(2),
              3.0 * r.Find("accel_bias_z")->std_error);
  EXPECT_NEAR(r.Find("airspeed_scale")->estimate, 1.04, 3.0 * r.Find("airspeed_scale")->std_error);
  // The wind time history follows the ramp at the knots.
  double worst = 0.0;
  for (std::size_t j = 0; j < r.wind.t_s.size(); ++j)
    worst = std::max(worst, (r.wind.wind_ned[j] - wind(r.wind.t_s[j])).norm());
  EXPECT_LT(worst, 0.5);
  // Validation with the wind re-fitted on the held-out 20 %: the model still explains a_z.
  ASSERT_FALSE(r.validation_stats.empty());
  for (const auto& st : r.validation_stats) {
    if (st.channel == kChAz) {
      EXPECT_GT(st.r_squared, 0.9);
    }
  }
}

// With the wind fixed and only lift coefficients free, a_x and a_z are linear in (CL0, CLalpha,
// CLde) with regressors (qbar S / m) [sin(alpha), -cos(alpha)] x [1, alpha, delta_e]; the fit's
// Cramer-Rao standard errors must equal sigma sqrt(diag((X^T X)^-1)) of that linear problem.
TEST(Fit, StandardErrorsMatchAnalyticLinearLeastSquares) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 1500;
  const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  FitOptions o = BaseOptions();
  o.free_params = {kCL0, kCLalpha, kCLde};
  o.wind.model = WindModel::kFixed;
  o.wind.fixed_ned = kWind;
  o.residuals.airspeed = false;
  o.covariance.coloured_residuals = false;
  const FitResult r = FitAerodynamicModel(data, nullptr, LiftWrongPrior(), o, &truth, nullptr);

  Eigen::Matrix3d xtx = Eigen::Matrix3d::Zero();
  for (const FitSample& s : data.samples) {
    const Vec3d vb = s.r_body_ned * (s.v_ground_ned - kWind);
    const double v2 = vb.squaredNorm();
    const double alpha = std::atan2(vb(2), vb(0));
    const double k = 0.5 * data.density_kg_m3 * v2 * truth.wing_area_m2 / truth.mass_kg;
    const Eigen::Vector3d reg(1.0, alpha, s.controls.delta_e);
    const Eigen::Vector3d gx = k * std::sin(alpha) * reg / o.sigmas.accel_m_s2;
    const Eigen::Vector3d gz = -k * std::cos(alpha) * reg / o.sigmas.accel_m_s2;
    xtx += gx * gx.transpose() + gz * gz.transpose();
  }
  const Eigen::Matrix3d c = xtx.inverse();
  const char* names[3] = {"CL0", "CLalpha", "CLde"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.Find(names[i])->std_error_crb / std::sqrt(c(i, i)), 1.0, 1e-6) << names[i];
    // Linear problem: the estimate is exact up to the noise.
    EXPECT_LT(std::abs(r.Find(names[i])->estimate - r.Find(names[i])->truth),
              3.5 * r.Find(names[i])->std_error_crb)
        << names[i];
  }
  const double rho01 = c(0, 1) / std::sqrt(c(0, 0) * c(1, 1));
  // correlation is taken from the reported (white, s^2-scaled) covariance: same shape as C.
  EXPECT_NEAR(r.correlation(0, 1), rho01, 1e-6);
}

// Monte Carlo over noise seeds: the spread of the estimates matches the reported standard errors.
TEST(Fit, StandardErrorsMatchMonteCarloSpread) {
  const Aircraft truth = Truth();
  const int reps = 40;
  std::vector<std::vector<double>> est(6);
  std::vector<double> se_mean(6, 0.0);
  const char* names[6] = {"CL0", "CLalpha", "CD0", "wind_n", "wind_e", "wind_d"};
  for (int rep = 0; rep < reps; ++rep) {
    SyntheticOptions so;
    so.samples = 1200;
    so.seed = 100 + static_cast<std::uint64_t>(rep);
    const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
    FitOptions o = BaseOptions();
    o.covariance.coloured_residuals = false;
    const FitResult r = FitAerodynamicModel(data, nullptr, WrongPrior(), o, &truth, nullptr);
    for (int i = 0; i < 6; ++i) {
      est[static_cast<std::size_t>(i)].push_back(r.Find(names[i])->estimate);
      se_mean[static_cast<std::size_t>(i)] += r.Find(names[i])->std_error / reps;
    }
  }
  for (int i = 0; i < 6; ++i) {
    const auto& e = est[static_cast<std::size_t>(i)];
    double m = 0.0;
    for (double v : e) m += v / reps;
    double s2 = 0.0;
    for (double v : e) s2 += (v - m) * (v - m) / (reps - 1);
    // The sample std of 40 draws has a relative standard error of about 11 %: allow 35 %.
    EXPECT_NEAR(std::sqrt(s2) / se_mean[static_cast<std::size_t>(i)], 1.0, 0.35) << names[i];
  }
}

// AR(1) accelerometer noise (coefficient 0.9): white-residual standard errors understate the spread
// by about sqrt((1 + 0.9) / (1 - 0.9)) = 4.4 for slowly varying regressors; the corrected ones
// match it.
TEST(Fit, ColouredResidualCorrectionMatchesMonteCarloSpread) {
  const Aircraft truth = Truth();
  const int reps = 40;
  std::vector<double> est;
  double se_white = 0.0, se_coloured = 0.0;
  for (int rep = 0; rep < reps; ++rep) {
    SyntheticOptions so;
    so.samples = 1500;
    so.ar_coefficient = 0.9;
    so.seed = 500 + static_cast<std::uint64_t>(rep);
    const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
    FitOptions o = BaseOptions();
    o.wind.model = WindModel::kFixed;
    o.wind.fixed_ned = kWind;
    o.free_params = {kCL0, kCLalpha};
    o.residuals.airspeed = false;
    o.covariance.coloured_residuals = true;
    o.covariance.max_lag_s = 2.0;  // 100 samples, about 22 correlation times
    const FitResult r = FitAerodynamicModel(data, nullptr, LiftWrongPrior(), o, &truth, nullptr);
    est.push_back(r.Find("CL0")->estimate);
    se_white += r.Find("CL0")->std_error_white / reps;
    se_coloured += r.Find("CL0")->std_error / reps;
  }
  double m = 0.0;
  for (double v : est) m += v / reps;
  double s2 = 0.0;
  for (double v : est) s2 += (v - m) * (v - m) / (reps - 1);
  const double spread = std::sqrt(s2);
  EXPECT_NEAR(se_coloured / spread, 1.0, 0.35);
  EXPECT_LT(se_white / spread, 0.5);
}

// Alpha held exactly constant: the CL0 and CLalpha columns of the Jacobian are proportional.
TEST(Fit, DetectsDesignedRankDeficiency) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 1000;
  so.constant_alpha = true;
  const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  FitOptions o = BaseOptions();
  o.free_params = {kCL0, kCLalpha};
  o.wind.model = WindModel::kFixed;
  o.wind.fixed_ned = kWind;
  const FitResult r = FitAerodynamicModel(data, nullptr, LiftWrongPrior(), o, &truth, nullptr);
  EXPECT_TRUE(r.rank_deficient);
  EXPECT_EQ(r.rank, 1);
  ASSERT_FALSE(r.issues.empty());
  EXPECT_EQ(r.issues[0].kind, IssueKind::kRankDeficient);
  ASSERT_EQ(r.issues[0].parameters.size(), 2u);
  EXPECT_TRUE((r.issues[0].parameters[0] == "CL0" && r.issues[0].parameters[1] == "CLalpha") ||
              (r.issues[0].parameters[0] == "CLalpha" && r.issues[0].parameters[1] == "CL0"));
  EXPECT_NE(r.issues[0].advice.find("angle of attack"), std::string::npos) << r.issues[0].advice;
  EXPECT_FALSE(r.Find("CL0")->identified);
  EXPECT_FALSE(r.Find("CLalpha")->identified);
  // The combination CL0 + CLalpha alpha0 is still determined by the data: the fitted lift matches
  // truth.
  const double cl_fit = r.fitted.params[kCL0] + r.fitted.params[kCLalpha] * so.alpha0;
  const double cl_true = truth.params[kCL0] + truth.params[kCLalpha] * so.alpha0;
  EXPECT_NEAR(cl_fit, cl_true, 2e-3);
}

// Level flight at one airspeed with the wind unknown: CL0, CLalpha and the vertical wind are nearly
// collinear; the fit must say so instead of reporting confident numbers.
TEST(Fit, LevelFlightReportsUnidentifiablePairs) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 2000;
  so.constant_alpha = true;
  so.level = true;
  // Small alpha variation from "turbulence" so the problem is not exactly singular.
  const FitData data = MakeSyntheticData(
      truth, so, [](double t) { return Vec3d(5.0, 5.0, -1.0 + 0.2 * std::sin(0.8 * t)); });
  FitOptions o = BaseOptions();
  const FitResult r = FitAerodynamicModel(data, nullptr, WrongPrior(), o, &truth, nullptr);
  EXPECT_FALSE(r.Identified());
  EXPECT_FALSE(r.Find("CL0")->identified);
  EXPECT_FALSE(r.Find("CLalpha")->identified);
  EXPECT_FALSE(r.Find("wind_d")->identified);
  bool lift_pair = false, wind_pair = false;
  for (const auto& issue : r.issues) {
    const auto has = [&](const std::string& n) {
      return std::find(issue.parameters.begin(), issue.parameters.end(), n) !=
             issue.parameters.end();
    };
    if (has("CL0") && has("CLalpha")) lift_pair = true;
    if (has("wind_d") && (has("CL0") || has("CLalpha"))) {
      wind_pair = true;
      EXPECT_NE(issue.advice.find("turns or orbits"), std::string::npos) << issue.advice;
    }
  }
  EXPECT_TRUE(lift_pair);
  EXPECT_TRUE(wind_pair);
}

TEST(Fit, RejectsCoefficientUnusedByTheModelForm) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 200;
  const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  FitOptions o = BaseOptions();
  o.free_params = {kCDbeta2};
  EXPECT_THROW(FitAerodynamicModel(data, nullptr, truth, o, nullptr, nullptr), InputError);
}

// The moment equations: pitch, roll and yaw coefficients from angular accelerations.
TEST(Fit, MomentEquationsRecoverMomentCoefficients) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 2000;
  const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  Aircraft prior = Truth();
  prior.params[kCm0] += 0.02;
  prior.params[kCmalpha] *= 2.0;
  prior.params[kCmde] -= 0.05;
  prior.params[kClda] *= 0.7;
  prior.params[kCnbeta] *= 1.5;
  FitOptions o = BaseOptions();
  o.free_params = {kCm0, kCmalpha, kCmde, kClda, kCnbeta};
  o.residuals.moments = true;
  const FitResult r = FitAerodynamicModel(data, nullptr, prior, o, &truth, nullptr);
  ASSERT_TRUE(r.channels.on[kChMomentM]);
  for (const char* name : {"Cm0", "Cmalpha", "Cmde", "Clda", "Cnbeta"}) {
    const auto* q = r.Find(name);
    ASSERT_NE(q, nullptr) << name;
    EXPECT_LT(std::abs(q->estimate - q->truth), 3.0 * q->std_error)
        << name << " est " << q->estimate << " truth " << q->truth;
    EXPECT_LT(q->std_error, 0.1 * std::abs(q->truth)) << name;
  }
}

// Outliers on a_z (5 m/s on every 10th sample where the alpha excitation is high, so they bias the
// lift slope): least squares is dragged off, Huber and Cauchy are not.
TEST(Fit, RobustLossesResistOutliers) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 2000;
  FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  for (std::size_t i = 0; i < data.samples.size(); i += 10) {
    if (std::sin(0.9 * data.samples[i].t_s + 0.3) > 0.5)
      data.samples[i].specific_force_body(2) -= 5.0;
  }
  FitOptions o = BaseOptions();
  const FitResult plain = FitAerodynamicModel(data, nullptr, WrongPrior(), o, &truth, nullptr);
  const double plain_err = std::abs(plain.Find("CLalpha")->estimate - truth.params[kCLalpha]);
  EXPECT_GT(plain_err, 5.0 * plain.Find("CLalpha")->std_error);
  for (LossType loss : {LossType::kHuber, LossType::kCauchy}) {
    o.loss.type = loss;
    o.loss.scale = 3.0;
    const FitResult r = FitAerodynamicModel(data, nullptr, WrongPrior(), o, &truth, nullptr);
    const double err = std::abs(r.Find("CLalpha")->estimate - truth.params[kCLalpha]);
    EXPECT_LT(err, 0.3 * plain_err) << "loss " << static_cast<int>(loss);
  }
}

// A residual that cannot be evaluated (a non-finite measurement slipped into prepared data) makes
// Ceres fail: a JobError that carries Ceres's report.
TEST(Fit, FailedSolveIsAJobErrorWithTheCeresReport) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 300;
  FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  data.samples[17].specific_force_body(2) = std::nan("");
  FitOptions o = BaseOptions();
  try {
    FitAerodynamicModel(data, nullptr, WrongPrior(), o, &truth, nullptr);
    FAIL() << "expected JobError";
  } catch (const JobError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the aerodynamic fit failed (Ceres FAILURE"), std::string::npos) << m;
    EXPECT_NE(m.find("Solver Summary"), std::string::npos) << m;
  }
}

TEST(Fit, ProgressLinesShowIterationsAndCost) {
  const Aircraft truth = Truth();
  SyntheticOptions so;
  so.samples = 500;
  const FitData data = MakeSyntheticData(truth, so, [](double) { return kWind; });
  FitOptions o = BaseOptions();
  o.solver.progress = true;
  std::ostringstream out;
  FitAerodynamicModel(data, nullptr, WrongPrior(), o, &truth, &out);
  EXPECT_NE(out.str().find("fit: iter   0  cost"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("fit: iter   1  cost"), std::string::npos) << out.str();
}

TEST(Identifiability, AdviceNamesTheSeparatingExcitation) {
  EXPECT_NE(ExcitationAdvice("CL0", "CLalpha").find("level flight"), std::string::npos);
  EXPECT_NE(ExcitationAdvice("wind_d", "CL0").find("vertical wind"), std::string::npos);
  EXPECT_NE(ExcitationAdvice("CD0", "T_p").find("throttle"), std::string::npos);
  EXPECT_NE(ExcitationAdvice("wind_n", "airspeed_scale").find("heading"), std::string::npos);
  EXPECT_NE(ExcitationAdvice("Clp", "Clda").find("aileron"), std::string::npos);
}

}  // namespace
}  // namespace aerosens::identification
