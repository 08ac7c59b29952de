// The EKF update and prediction against independent dense-matrix references: the sequential Joseph
// update equals the batch update K = P H^T (H P H^T + R)^-1 of docs/method.md §6, the NIS equals
// y^T S^-1 y, sub-stepping equals repeated prediction, and the wind noise coupling leaves the
// ground velocity untouched. Plus health handling: yaw wrap, non-finite inputs and divergence. The
// same references for the filter with offset states (EkfT<2>), and its reduction to the plain
// filter when the offsets are frozen.
#include "core/estimation/ekf.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "core/aircraft/aircraft.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

class EkfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    aircraft_ = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
    constants_ = EkfModelConstants(aircraft_, 1.219);
    x0_ << 16.7, 0.2, 0.75, 0.01, -0.02, 0.015, 0.4, 0.04, 0.05, 4.5, 5.2, -0.9;
  }
  Aircraft aircraft_;
  EkfModelConstants constants_;
  StateVector x0_;
  Controls<double> u_{0.003, 0.02, 0.42};
};

TEST_F(EkfTest, SequentialJosephUpdateEqualsBatchUpdate) {
  EkfOptions options;
  Ekf ekf(constants_, options);
  ekf.Initialize(x0_);
  // A few predictions build correlations between all states.
  for (int i = 0; i < 5; ++i) ekf.Predict(0.01, u_);
  const StateVector x_prior = ekf.x();
  const StateMatrix p_prior = ekf.P();

  ObsVector z;
  z << 21.0, 10.6, -0.2, 0.012, -0.018, 0.02, 0.43, 0.035, 0.06, 0.25, -0.05, -9.6, 16.9;
  ekf.BeginUpdate(u_);
  ekf.FuseRates(z.segment<3>(Obs::kP));
  ekf.FuseAttitude(z.segment<3>(Obs::kPsi));
  ekf.FuseAirspeed(z(Obs::kAirspeed));
  ekf.FuseGnss(z.segment<3>(Obs::kVn));
  ekf.FuseAccelerometer(z.segment<3>(Obs::kAx));
  ASSERT_TRUE(ekf.EndStep()) << ekf.reason();

  // Batch reference with dense matrices.
  const EkfModel model(constants_);
  ObsVector h_x;
  ObsJacobian h;
  model.ObserveAll(x_prior, u_, &h_x, &h);
  ObsVector y = z - h_x;
  y(Obs::kPsi) = WrapPi(y(Obs::kPsi));
  ObsVector r_diag;
  r_diag << options.sigma_gnss_velocity_m_s, options.sigma_rate_rad_s, options.sigma_attitude_rad,
      options.sigma_accel_m_s2, options.sigma_airspeed_m_s;
  const Eigen::Matrix<double, Obs::kSize, Obs::kSize> r = r_diag.cwiseProduct(r_diag).asDiagonal();
  const Eigen::Matrix<double, Obs::kSize, Obs::kSize> s = h * p_prior * h.transpose() + r;
  const Eigen::Matrix<double, State::kSize, Obs::kSize> k = p_prior * h.transpose() * s.inverse();
  StateVector x_post = x_prior + k * y;
  x_post(State::kPsi) = WrapPi(x_post(State::kPsi));
  const StateMatrix ikh = StateMatrix::Identity() - k * h;
  const StateMatrix p_post = ikh * p_prior * ikh.transpose() + k * r * k.transpose();

  for (int i = 0; i < State::kSize; ++i) {
    EXPECT_NEAR(ekf.x()(i), x_post(i), 1e-9 * (1.0 + std::abs(x_post(i)))) << "state " << i;
  }
  for (int i = 0; i < State::kSize; ++i) {
    for (int j = 0; j < State::kSize; ++j) {
      EXPECT_NEAR(ekf.P()(i, j), p_post(i, j), 1e-9 * std::sqrt(p_post(i, i) * p_post(j, j)))
          << "P(" << i << "," << j << ")";
    }
  }
  EXPECT_EQ(ekf.P(), ekf.P().transpose());

  // NIS: the first group's is its marginal y^T S^-1 y; all groups together give the full one.
  const Eigen::Matrix3d s_rates = s.block<3, 3>(Obs::kP, Obs::kP);
  const Vec3d y_rates = y.segment<3>(Obs::kP);
  EXPECT_NEAR(ekf.step_nis(EkfSensor::kRates), y_rates.dot(s_rates.inverse() * y_rates), 1e-9);
  double nis_sum = 0.0;
  for (int g = 0; g < kNumEkfSensors; ++g) nis_sum += ekf.step_nis(static_cast<EkfSensor>(g));
  const double nis_full = y.dot(s.inverse() * y);
  EXPECT_NEAR(nis_sum, nis_full, 1e-8 * nis_full);
  EXPECT_EQ(ekf.step_nis_rows(EkfSensor::kGnss), 3);
  EXPECT_EQ(ekf.step_nis_rows(EkfSensor::kAirspeed), 1);
}

TEST_F(EkfTest, PredictionIsForwardEulerWithFPFtPlusQ) {
  EkfOptions options;
  options.wind_couples_air_velocity = false;
  Ekf ekf(constants_, options);
  ekf.Initialize(x0_);
  const StateMatrix p0 = ekf.P();
  const double dt = 0.01;
  ekf.Predict(dt, u_);
  const EkfModel model(constants_);
  StateVector x_next;
  StateMatrix f;
  model.EulerStep(x0_, u_, dt, &x_next, &f);
  StateVector q;
  q << options.q_air_velocity_m_s2, options.q_rate_rad_s2, options.q_attitude_rad_s,
      options.q_wind_m_s2;
  const StateMatrix p_ref =
      f * p0 * f.transpose() + StateMatrix(q.cwiseProduct(q).asDiagonal()) * dt;
  for (int i = 0; i < State::kSize; ++i)
    EXPECT_NEAR(ekf.x()(i), x_next(i), 1e-12 * (1.0 + std::abs(x_next(i))));
  EXPECT_LT((ekf.P() - p_ref).cwiseAbs().maxCoeff(), 1e-12 * p_ref.cwiseAbs().maxCoeff());
}

TEST_F(EkfTest, LongIntervalIsSubSteppedLikeRepeatedPredictions) {
  EkfOptions options;
  options.max_prediction_step_s = 0.02;
  Ekf a(constants_, options), b(constants_, options);
  a.Initialize(x0_);
  b.Initialize(x0_);
  a.Predict(0.05, u_);  // 3 sub-steps of 0.05 / 3
  for (int i = 0; i < 3; ++i) b.Predict(0.05 / 3.0, u_);
  EXPECT_LT((a.x() - b.x()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.P() - b.P()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(EkfTest, WindNoiseChangesAirVelocityButNotGroundVelocity) {
  // With the coupling, a wind random walk moves V_b by -R^T dW, so the predicted GNSS velocity
  // R V_b + W gains (almost) no variance while the wind does.
  EkfOptions options;
  options.p0_air_velocity_m_s = Vec3d::Constant(1e-6);
  options.p0_rate_rad_s = Vec3d::Constant(1e-6);
  options.p0_attitude_rad = Vec3d::Constant(1e-6);
  options.p0_wind_m_s = Vec3d::Constant(1e-6);
  options.q_air_velocity_m_s2 = Vec3d::Constant(1e-6);
  options.q_rate_rad_s2 = Vec3d::Constant(1e-6);
  options.q_attitude_rad_s = Vec3d::Constant(1e-6);
  options.q_wind_m_s2 = Vec3d(0.3, 0.4, 0.5);
  Ekf ekf(constants_, options);
  ekf.Initialize(x0_);
  const double dt = 0.01;
  ekf.Predict(dt, u_);
  const EkfModel model(constants_);
  ObsVector z;
  ObsJacobian h;
  model.ObserveAll(ekf.x(), u_, &z, &h);
  const Eigen::Matrix3d ground_cov = (h * ekf.P() * h.transpose()).block<3, 3>(Obs::kVn, Obs::kVn);
  const Eigen::Matrix3d wind_cov = ekf.P().block<3, 3>(State::kWindN, State::kWindN);
  EXPECT_NEAR(wind_cov(0, 0), 0.09 * dt, 1e-9);
  EXPECT_NEAR(wind_cov(2, 2), 0.25 * dt, 1e-9);
  EXPECT_LT(ground_cov.cwiseAbs().maxCoeff(), 1e-3 * wind_cov(0, 0));
}

TEST_F(EkfTest, YawInnovationIsWrapped) {
  EkfOptions options;
  Ekf ekf(constants_, options);
  StateVector x = x0_;
  x(State::kPsi) = 179.5 * kDegToRad;
  ekf.Initialize(x);
  ekf.BeginUpdate(u_);
  ekf.FuseAttitude(Vec3d(-179.5 * kDegToRad, x(State::kTheta), x(State::kPhi)));
  ASSERT_TRUE(ekf.EndStep());
  // The measurement is 1 deg away across the wrap; the estimate moves towards it, not 359 deg back.
  const double psi_deg = ekf.x()(State::kPsi) * kRadToDeg;
  EXPECT_GT(std::abs(psi_deg), 179.5);
  EXPECT_NEAR(
      ekf.step_nis(EkfSensor::kAttitude),
      std::pow(1.0 * kDegToRad, 2) / (std::pow(2.0 * kDegToRad, 2) + std::pow(1.0 * kDegToRad, 2)),
      1e-9);
}

TEST_F(EkfTest, NonFiniteMeasurementRowsAreSkippedAndCounted) {
  Ekf ekf(constants_, EkfOptions{});
  ekf.Initialize(x0_);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ekf.Predict(0.01, u_);
  ekf.BeginUpdate(u_);
  ekf.FuseRates(Vec3d(nan, 0.0, 0.01));
  ekf.FuseAttitude(Vec3d(0.4, inf, 0.05));
  ekf.FuseAirspeed(nan);
  ekf.FuseGnss(Vec3d(20.0, nan, -0.1));
  ekf.FuseAccelerometer(Vec3d(0.2, 0.0, -inf));
  ASSERT_TRUE(ekf.EndStep());
  EXPECT_TRUE(ekf.x().allFinite());
  EXPECT_TRUE(ekf.P().allFinite());
  EXPECT_EQ(ekf.skipped_rows(EkfSensor::kRates), 1);
  EXPECT_EQ(ekf.skipped_rows(EkfSensor::kAttitude), 1);
  EXPECT_EQ(ekf.skipped_rows(EkfSensor::kAirspeed), 1);
  EXPECT_EQ(ekf.skipped_rows(EkfSensor::kGnss), 1);
  EXPECT_EQ(ekf.skipped_rows(EkfSensor::kAccel), 1);
  EXPECT_EQ(ekf.step_nis_rows(EkfSensor::kRates), 2);
  EXPECT_EQ(ekf.step_nis_rows(EkfSensor::kGnss), 2);
  EXPECT_TRUE(std::isnan(ekf.step_nis(EkfSensor::kAirspeed)));
}

TEST_F(EkfTest, OverflowingModelStopsWithDivergedStatusNotNaN) {
  Ekf ekf(constants_, EkfOptions{});
  ekf.Initialize(x0_);
  const Controls<double> absurd{0.0, 0.0, 1e308};  // thrust overflows to inf
  ekf.Predict(0.01, absurd);
  ekf.BeginUpdate(absurd);
  ekf.FuseRates(Vec3d::Zero());
  EXPECT_FALSE(ekf.EndStep());
  EXPECT_TRUE(ekf.diverged());
  EXPECT_NE(ekf.reason().find("non-finite"), std::string::npos) << ekf.reason();
  // After divergence every call is a no-op and keeps reporting the first reason.
  const std::string reason = ekf.reason();
  ekf.Predict(0.01, u_);
  ekf.BeginUpdate(u_);
  ekf.FuseGnss(Vec3d(20.0, 10.0, 0.0));
  EXPECT_FALSE(ekf.EndStep());
  EXPECT_EQ(ekf.reason(), reason);
}

TEST_F(EkfTest, NonFiniteInitialStateIsDiverged) {
  Ekf ekf(constants_, EkfOptions{});
  StateVector x = x0_;
  x(State::kWindE) = std::numeric_limits<double>::quiet_NaN();
  ekf.Initialize(x);
  EXPECT_TRUE(ekf.diverged());
  EXPECT_FALSE(ekf.EndStep());
}

TEST_F(EkfTest, LossOfPositiveDefinitenessIsDetected) {
  EkfOptions options;
  options.pd_check_interval_steps = 1;
  // The health check of a fresh filter whose covariance `edit` has changed: (healthy, reason).
  const auto check = [&](const auto& edit) {
    Ekf ekf(constants_, options);
    ekf.Initialize(x0_);
    StateMatrix p = ekf.P();
    edit(p);
    ekf.SetCovariance(p);
    const bool healthy = ekf.EndStep();
    return std::make_pair(healthy, ekf.reason());
  };
  // The u-v-w block [[1, c, -c], [c, 1, c], [-c, c, 1]]: its eigenvalues are 1 + c, 1 + c, 1 - 2 c,
  // every 2x2 principal minor is 1 - c^2.
  const auto uvw_block = [](StateMatrix& p, double c) {
    p.block<3, 3>(State::kU, State::kU) << 1.0, c, -c, c, 1.0, c, -c, c, 1.0;
  };
  // Positive diagonal but indefinite: the u-v block [[1, 2], [2, 1]] has eigenvalue -1.
  const auto [uv_ok, uv_reason] = check([](StateMatrix& p) {
    p(State::kU, State::kU) = 1.0;
    p(State::kV, State::kV) = 1.0;
    p(State::kU, State::kV) = p(State::kV, State::kU) = 2.0;
  });
  EXPECT_FALSE(uv_ok);
  EXPECT_NE(uv_reason.find("pivot"), std::string::npos) << uv_reason;
  // c = 0.9: every 2x2 minor positive, the block not (1 - 2 c < 0): only a test of the whole
  // matrix sees it.
  const auto [minors_ok, minors_reason] = check([&](StateMatrix& p) { uvw_block(p, 0.9); });
  EXPECT_FALSE(minors_ok);
  EXPECT_NE(minors_reason.find("pivot"), std::string::npos) << minors_reason;
  // Positive definite however badly conditioned: c = -0.9999 (eigenvalues 1e-4, 1e-4, 2.9998) and
  // a wind pair correlated at 0.999 passes.
  const auto [conditioned_ok, conditioned_reason] = check([&](StateMatrix& p) {
    uvw_block(p, -0.9999);
    p(State::kWindN, State::kWindE) = p(State::kWindE, State::kWindN) =
        0.999 * std::sqrt(p(State::kWindN, State::kWindN) * p(State::kWindE, State::kWindE));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<StateMatrix>(p).eigenvalues().minCoeff(), 0.0);
  });
  EXPECT_TRUE(conditioned_ok) << conditioned_reason;
  const auto [variance_ok, variance_reason] =
      check([](StateMatrix& p) { p(State::kWindD, State::kWindD) = -1e-3; });
  EXPECT_FALSE(variance_ok);
  EXPECT_NE(variance_reason.find("positive definiteness"), std::string::npos) << variance_reason;
}

// The offsets filter (K = 2: CL0, CD0) against the same dense references: the prediction is
// F P F^T + Q with the offset columns of F and the offsets' random-walk Q, and the sequential
// update is the batch update over all 14 states.
class EkfOffsetsTest : public EkfTest {
 protected:
  void SetUp() override {
    EkfTest::SetUp();
    x0k_.head<State::kSize>() = x0_;
    x0k_.tail<2>() << 0.01, -0.002;
  }
  // The process noise densities q of the 14 states (q^2 dt is the prediction's Q).
  StateVectorOf<2> NoiseDensities(const EkfOptions& options) const {
    StateVectorOf<2> q;
    q << options.q_air_velocity_m_s2, options.q_rate_rad_s2, options.q_attitude_rad_s,
        options.q_wind_m_s2, offsets_.coefficients[0].process_noise_per_sqrt_s,
        offsets_.coefficients[1].process_noise_per_sqrt_s;
    return q;
  }
  // A filter after one accelerometer update, so that the offsets are correlated with the other
  // states before a prediction is tested.
  EkfT<2> CorrelatedFilter(const EkfOptions& options, const OffsetOptions& offsets) const {
    EkfT<2> ekf(constants_, options, offsets);
    ekf.Initialize(x0k_);
    ekf.BeginUpdate(u_);
    ekf.FuseAccelerometer(Vec3d(0.3, -0.05, -9.4));
    EXPECT_TRUE(ekf.EndStep()) << ekf.reason();
    return ekf;
  }
  // F P0 F^T + Q dt, the prediction's covariance with the random-walk Q of the 14 states.
  StateMatrixOf<2> Propagated(const StateMatrixOf<2>& f, const StateMatrixOf<2>& p0,
                              const EkfOptions& options, double dt) const {
    const StateVectorOf<2> q = NoiseDensities(options);
    return f * p0 * f.transpose() + StateMatrixOf<2>(q.cwiseProduct(q).asDiagonal()) * dt;
  }
  // x within 1e-12 (1 + |x_ref|) per state and P within 1e-12 sqrt(P_ref,ii P_ref,jj) per element.
  static void ExpectStateAndCovariance(const EkfT<2>& ekf, const StateVectorOf<2>& x_ref,
                                       const StateMatrixOf<2>& p_ref) {
    for (int i = 0; i < State::kSize + 2; ++i) {
      EXPECT_NEAR(ekf.x()(i), x_ref(i), 1e-12 * (1.0 + std::abs(x_ref(i)))) << "state " << i;
      for (int j = 0; j < State::kSize + 2; ++j) {
        EXPECT_NEAR(ekf.P()(i, j), p_ref(i, j), 1e-12 * std::sqrt(p_ref(i, i) * p_ref(j, j)))
            << "P(" << i << "," << j << ")";
      }
    }
  }
  OffsetOptions offsets_;  // the default: CL0 and CD0
  StateVectorOf<2> x0k_;
};

TEST_F(EkfOffsetsTest, PredictionIsForwardEulerWithFPFtPlusQ) {
  EkfOptions options;
  options.wind_couples_air_velocity = false;
  OffsetOptions one_step = offsets_;
  one_step.state_integration = OffsetOptions::StateIntegration::kEuler;
  one_step.max_prediction_step_s = 0.01;  // the state in one step, as the covariance
  EkfT<2> ekf = CorrelatedFilter(options, one_step);
  const StateVectorOf<2> x = ekf.x();
  const StateMatrixOf<2> p0 = ekf.P();
  const double dt = 0.01;
  ekf.Predict(dt, u_);
  const EkfModelT<2> model(ekf.model().constants());
  StateVectorOf<2> x_next;
  StateMatrixOf<2> f;
  model.EulerStep(x, u_, dt, &x_next, &f);
  const StateVectorOf<2> q = NoiseDensities(options);
  ExpectStateAndCovariance(ekf, x_next, Propagated(f, p0, options, dt));
  // The offsets' own variances grow by q^2 dt only (their rows of F are identity rows).
  EXPECT_NEAR(ekf.P()(State::kOffset, State::kOffset),
              p0(State::kOffset, State::kOffset) + q(State::kOffset) * q(State::kOffset) * dt,
              1e-15);
}

// With offsets.state_integration euler and max_prediction_step_s = 5 ms a 10 ms prediction
// integrates the state in two forward Euler steps (the second from the state after the first) and
// propagates the covariance once over the 10 ms with the Jacobian at the start.
TEST_F(EkfOffsetsTest, StateIsIntegratedInSubStepsAndTheCovarianceOnce) {
  EkfOptions options;
  options.wind_couples_air_velocity = false;
  OffsetOptions euler = offsets_;
  euler.state_integration = OffsetOptions::StateIntegration::kEuler;
  ASSERT_DOUBLE_EQ(euler.max_prediction_step_s, 0.005);
  EkfT<2> ekf = CorrelatedFilter(options, euler);
  const StateVectorOf<2> x = ekf.x();
  const StateMatrixOf<2> p0 = ekf.P();
  ekf.Predict(0.01, u_);
  const EkfModelT<2> model(ekf.model().constants());
  StateVectorOf<2> x_half, x_next, unused_x;
  StateMatrixOf<2> f_half, unused_f, f_whole;
  model.EulerStep(x, u_, 0.005, &x_half, &f_half);
  model.EulerStep(x_half, u_, 0.005, &x_next, &unused_f);
  model.EulerStep(x, u_, 0.01, &unused_x, &f_whole);
  ExpectStateAndCovariance(ekf, x_next, Propagated(f_whole, p0, options, 0.01));
  // The two half steps are not one whole step: the test can tell them apart.
  EXPECT_GT((x_next - unused_x).head<State::kDynamic>().cwiseAbs().maxCoeff(), 1e-9);
}

// The default state integration (taylor): x + h f + h^2/2 A f + h^3/6 A^2 f over the covariance
// step, with A = df/dx from the dense Jacobian of EulerStep (F = I + h A), and the covariance as
// forward Euler's.
TEST_F(EkfOffsetsTest, TaylorStateStepIsTheSeriesWithTheCovarianceStepsJacobian) {
  EkfOptions options;
  options.wind_couples_air_velocity = false;
  ASSERT_EQ(offsets_.state_integration, OffsetOptions::StateIntegration::kTaylor);
  EkfT<2> ekf = CorrelatedFilter(options, offsets_);
  const StateVectorOf<2> x = ekf.x();
  const StateMatrixOf<2> p0 = ekf.P();
  const double h = 0.01;
  ekf.Predict(h, u_);
  const EkfModelT<2> model(ekf.model().constants());
  StateVectorOf<2> x_euler;
  StateMatrixOf<2> f_jac;
  model.EulerStep(x, u_, h, &x_euler, &f_jac);
  const StateVectorOf<2> f = (x_euler - x) / h;  // zero in the wind and offset rows
  const StateMatrixOf<2> a = (f_jac - StateMatrixOf<2>::Identity()) / h;
  const StateVectorOf<2> x_ref = x + h * f + h * h / 2.0 * (a * f) + h * h * h / 6.0 * (a * a * f);
  ExpectStateAndCovariance(ekf, x_ref, Propagated(f_jac, p0, options, h));
  // The cubic term is there: without it the state differs by more than the tolerance.
  const StateVectorOf<2> second_order = x + h * f + h * h / 2.0 * (a * f);
  EXPECT_GT((ekf.x() - second_order).head<State::kDynamic>().cwiseAbs().maxCoeff(), 1e-9);
}

// The mean's integration error over one 10 ms step against a converged reference (classical RK4
// of the filter's own model in 0.1 ms steps, the offsets and controls held): the Taylor step is
// much closer than forward Euler in two 5 ms sub-steps (the euler setting's default), and its
// error falls at least with the cube of the step (it is exact to second order).
TEST_F(EkfOffsetsTest, TaylorStateStepIsCloserToTheExactMeanThanEulerSubSteps) {
  // A maneuvering state: pitching and rolling at 0.6 and 0.9 rad/s, 0.15 rad of sideslip-like v.
  StateVectorOf<2> x = x0k_;
  x.segment<3>(State::kU) << 17.5, 2.5, 1.4;
  x.segment<3>(State::kP) << 0.9, 0.6, -0.3;
  const EkfT<2> probe(constants_, EkfOptions{}, offsets_);
  const EkfModelT<2> model(probe.model().constants());
  const auto exact = [&](double t) {
    const auto deriv = [&](const StateVectorOf<2>& s) {
      StateVectorOf<2> out = StateVectorOf<2>::Zero();
      DynamicVector d;
      ForcesMoments<double> fm;
      model.Derivative(s, u_, EulerTrig::Of(s(State::kPsi), s(State::kTheta), s(State::kPhi)), &d,
                       &fm);
      out.head<State::kDynamic>() = d;
      return out;
    };
    StateVectorOf<2> s = x;
    const int n = static_cast<int>(std::lround(t / 1e-4));
    const double dt = t / n;
    for (int i = 0; i < n; ++i) {
      const StateVectorOf<2> k1 = deriv(s), k2 = deriv(s + 0.5 * dt * k1),
                             k3 = deriv(s + 0.5 * dt * k2), k4 = deriv(s + dt * k3);
      s += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return s;
  };
  const auto predicted = [&](const OffsetOptions& offsets, double h) {
    EkfT<2> ekf(constants_, EkfOptions{}, offsets);
    ekf.Initialize(x);
    ekf.Predict(h, u_);
    return ekf.x();
  };
  OffsetOptions euler = offsets_;
  euler.state_integration = OffsetOptions::StateIntegration::kEuler;
  const auto error = [](const StateVectorOf<2>& a, const StateVectorOf<2>& b) {
    return (a - b).head<State::kDynamic>().norm();
  };
  const double taylor_10ms = error(predicted(offsets_, 0.01), exact(0.01));
  const double taylor_5ms = error(predicted(offsets_, 0.005), exact(0.005));
  const double euler_10ms = error(predicted(euler, 0.01), exact(0.01));
  std::printf("taylor %.4g (5 ms: %.4g), euler %.4g\n", taylor_10ms, taylor_5ms, euler_10ms);
  EXPECT_LT(taylor_10ms, 0.25 * euler_10ms) << taylor_10ms << " against " << euler_10ms;
  EXPECT_GT(taylor_10ms / taylor_5ms, 6.0) << taylor_10ms << ", " << taylor_5ms;
}

TEST_F(EkfOffsetsTest, SequentialJosephUpdateEqualsBatchUpdate) {
  EkfOptions options;
  EkfT<2> ekf(constants_, options, offsets_);
  ekf.Initialize(x0k_);
  for (int i = 0; i < 5; ++i) ekf.Predict(0.01, u_);
  const StateVectorOf<2> x_prior = ekf.x();
  const StateMatrixOf<2> p_prior = ekf.P();
  ObsVector z;
  z << 21.0, 10.6, -0.2, 0.012, -0.018, 0.02, 0.43, 0.035, 0.06, 0.25, -0.05, -9.6, 16.9;
  ekf.BeginUpdate(u_);
  ekf.FuseRates(z.segment<3>(Obs::kP));
  ekf.FuseAttitude(z.segment<3>(Obs::kPsi));
  ekf.FuseAirspeed(z(Obs::kAirspeed));
  ekf.FuseGnss(z.segment<3>(Obs::kVn));
  ekf.FuseAccelerometer(z.segment<3>(Obs::kAx));
  ASSERT_TRUE(ekf.EndStep()) << ekf.reason();

  const EkfModelT<2> model(ekf.model().constants());
  ObsVector h_x;
  ObsJacobianOf<2> h;
  model.ObserveAll(x_prior, u_, &h_x, &h);
  ObsVector y = z - h_x;
  y(Obs::kPsi) = WrapPi(y(Obs::kPsi));
  ObsVector r_diag;
  r_diag << options.sigma_gnss_velocity_m_s, options.sigma_rate_rad_s, options.sigma_attitude_rad,
      options.sigma_accel_m_s2, options.sigma_airspeed_m_s;
  const Eigen::Matrix<double, Obs::kSize, Obs::kSize> r = r_diag.cwiseProduct(r_diag).asDiagonal();
  const Eigen::Matrix<double, Obs::kSize, Obs::kSize> s = h * p_prior * h.transpose() + r;
  const Eigen::Matrix<double, State::kSize + 2, Obs::kSize> k =
      p_prior * h.transpose() * s.inverse();
  StateVectorOf<2> x_post = x_prior + k * y;
  x_post(State::kPsi) = WrapPi(x_post(State::kPsi));
  const StateMatrixOf<2> ikh = StateMatrixOf<2>::Identity() - k * h;
  const StateMatrixOf<2> p_post = ikh * p_prior * ikh.transpose() + k * r * k.transpose();
  for (int i = 0; i < State::kSize + 2; ++i) {
    EXPECT_NEAR(ekf.x()(i), x_post(i), 1e-9 * (1.0 + std::abs(x_post(i)))) << "state " << i;
    for (int j = 0; j < State::kSize + 2; ++j) {
      EXPECT_NEAR(ekf.P()(i, j), p_post(i, j), 1e-9 * std::sqrt(p_post(i, i) * p_post(j, j)))
          << "P(" << i << "," << j << ")";
    }
  }
  // The accelerometer moved the offsets.
  EXPECT_NE(ekf.x()(State::kOffset), x_prior(State::kOffset));
}

// Offsets with a negligible prior and no process noise are constants at zero: the filter then
// reproduces the plain filter to rounding.
TEST_F(EkfOffsetsTest, FrozenOffsetsReproduceThePlainFilter) {
  OffsetOptions frozen = offsets_;
  for (int i = 0; i < 2; ++i) frozen.coefficients[static_cast<std::size_t>(i)] = {true, 0.0, 1e-12};
  frozen.state_integration = OffsetOptions::StateIntegration::kEuler;  // as the plain filter
  frozen.max_prediction_step_s = EkfOptions{}.max_prediction_step_s;   // in its steps
  Ekf plain(constants_, EkfOptions{});
  EkfT<2> with_offsets(constants_, EkfOptions{}, frozen);
  plain.Initialize(x0_);
  StateVectorOf<2> x0 = StateVectorOf<2>::Zero();
  x0.head<State::kSize>() = x0_;
  with_offsets.Initialize(x0);
  for (int k = 0; k < 50; ++k) {
    const Vec3d gnss(21.0, 10.6, -0.2);
    plain.Predict(0.01, u_);
    with_offsets.Predict(0.01, u_);
    plain.BeginUpdate(u_);
    with_offsets.BeginUpdate(u_);
    plain.FuseRates(Vec3d(0.01, -0.02, 0.015));
    with_offsets.FuseRates(Vec3d(0.01, -0.02, 0.015));
    plain.FuseAirspeed(16.9);
    with_offsets.FuseAirspeed(16.9);
    if (k % 10 == 0) {
      plain.FuseGnss(gnss);
      with_offsets.FuseGnss(gnss);
    }
    plain.FuseAccelerometer(Vec3d(0.25, -0.05, -9.6));
    with_offsets.FuseAccelerometer(Vec3d(0.25, -0.05, -9.6));
    ASSERT_TRUE(plain.EndStep());
    ASSERT_TRUE(with_offsets.EndStep());
  }
  for (int i = 0; i < State::kSize; ++i) {
    EXPECT_NEAR(with_offsets.x()(i), plain.x()(i), 1e-9 * (1.0 + std::abs(plain.x()(i))))
        << "state " << i;
    for (int j = 0; j < State::kSize; ++j) {
      EXPECT_NEAR(with_offsets.P()(i, j), plain.P()(i, j),
                  1e-9 * std::sqrt(plain.P()(i, i) * plain.P()(j, j)));
    }
  }
  EXPECT_LT(std::abs(with_offsets.x()(State::kOffset)), 1e-12);
}

TEST_F(EkfOffsetsTest, OffsetCountMustMatchK) {
  EXPECT_THROW((EkfT<3>(constants_, EkfOptions{}, offsets_)), std::invalid_argument);
  EXPECT_THROW((Ekf(constants_, EkfOptions{}, offsets_)), std::invalid_argument);
  static_assert(std::is_same_v<Ekf, EkfT<0>>);
}

}  // namespace
}  // namespace aerosens
