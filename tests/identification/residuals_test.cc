// The sample residual against a direct evaluation of the model, its autodiff Jacobian against
// central finite differences, and the coloured-residual covariance against the analytic long-run
// variance of an AR(1) process.
#include "identification/residuals.h"

#include <ceres/dynamic_autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/aircraft/parameters.h"
#include "core/math/random.h"
#include "identification/covariance.h"
#include "tests/identification/synthetic_data.h"

namespace aerosens::identification {
namespace {

struct Fixture {
  Aircraft ac = LoadAircraft(testing::AircraftConfigPath("study_flying_wing.yaml"));
  MassProperties mp{ac.mass_kg, ac.Inertia()};
  FitSample s;
  ResidualLayout layout;
  ChannelSet channels;
  Fixture() {
    s.t_s = 3.0;
    s.euler = Vec3d(0.7, 0.08, -0.3);
    s.r_body_ned = RotationNedFromBody(s.euler(0), s.euler(1), s.euler(2)).transpose();
    s.v_ground_ned = Vec3d(14.0, 8.0, -0.5);
    s.omega_body = Vec3d(0.1, -0.05, 0.2);
    s.omega_dot_body = Vec3d(0.3, -0.2, 0.1);
    s.specific_force_body = Vec3d(0.5, -0.2, -9.5);
    s.controls = {0.03, 0.02, 0.45};
    s.airspeed_m_s = 16.5;
    s.alpha_vane_rad = 0.05;
    s.beta_vane_rad = -0.01;
    layout.free_params = {kCL0, kCLalpha, kCD0, kCmalpha, kTp};
    layout.wind_knots = 2;
    layout.accel_axes = {true, false, true};
    layout.airspeed_scale = true;
    for (int c = 0; c < kNumFitChannels; ++c) {
      channels.on[static_cast<std::size_t>(c)] = true;
      channels.sigma[static_cast<std::size_t>(c)] = 0.1 + 0.05 * c;
    }
  }
};

TEST(SampleResidual, MatchesDirectModelEvaluation) {
  Fixture f;
  const double w = 0.3;
  const SampleResidual res(&f.ac, &f.mp, &f.s, 1.2, &f.layout, &f.channels, w);
  std::vector<double> coef = {0.1, 3.9, 0.02, -0.1, 9.0};
  std::vector<double> wa = {4.0, 5.0, -1.0}, wb = {5.0, 4.0, -0.5};
  double bx = 0.05, bz = -0.1, scale = 1.03;
  const double* p[] = {coef.data(), wa.data(), wb.data(), &bx, &bz, &scale};
  std::array<double, kNumFitChannels> r;
  ASSERT_TRUE(res(p, r.data()));

  Aircraft a = f.ac;
  a.params[kCL0] = coef[0];
  a.params[kCLalpha] = coef[1];
  a.params[kCD0] = coef[2];
  a.params[kCmalpha] = coef[3];
  a.params[kTp] = coef[4];
  const Vec3d wind = 0.7 * Vec3d(4.0, 5.0, -1.0) + 0.3 * Vec3d(5.0, 4.0, -0.5);
  const Vec3d vb = f.s.r_body_ned * (f.s.v_ground_ned - wind);
  const auto fm = ComputeForcesMoments(a, a.params, vb, f.s.omega_body, f.s.controls, 1.2);
  const Vec3d accel = fm.force_body / a.mass_kg + Vec3d(bx, 0.0, bz);
  const Vec3d m_meas =
      f.mp.inertia * f.s.omega_dot_body + f.s.omega_body.cross(f.mp.inertia * f.s.omega_body);
  const double expected[kNumFitChannels] = {accel(0) - f.s.specific_force_body(0),
                                            accel(1) - f.s.specific_force_body(1),
                                            accel(2) - f.s.specific_force_body(2),
                                            scale * vb.norm() - f.s.airspeed_m_s,
                                            std::atan2(vb(2), vb(0)) - f.s.alpha_vane_rad,
                                            std::asin(vb(1) / vb.norm()) - f.s.beta_vane_rad,
                                            fm.moment_body(0) - m_meas(0),
                                            fm.moment_body(1) - m_meas(1),
                                            fm.moment_body(2) - m_meas(2)};
  for (int c = 0; c < kNumFitChannels; ++c) {
    EXPECT_NEAR(r[static_cast<std::size_t>(c)],
                expected[c] / f.channels.sigma[static_cast<std::size_t>(c)], 1e-10)
        << kFitChannelNames[static_cast<std::size_t>(c)];
  }
}

TEST(SampleResidual, AutodiffJacobianMatchesCentralDifferences) {
  Fixture f;
  auto* functor = new SampleResidual(&f.ac, &f.mp, &f.s, 1.2, &f.layout, &f.channels, 0.3);
  ceres::DynamicAutoDiffCostFunction<SampleResidual, 8> cost(functor);
  const std::vector<int> sizes = {5, 3, 3, 1, 1, 1};
  for (int s : sizes) cost.AddParameterBlock(s);
  cost.SetNumResiduals(kNumFitChannels);
  std::vector<std::vector<double>> x = {
      {0.1, 3.9, 0.02, -0.1, 9.0}, {4.0, 5.0, -1.0}, {5.0, 4.0, -0.5}, {0.05}, {-0.1}, {1.03}};
  std::vector<const double*> ptrs;
  for (auto& b : x) ptrs.push_back(b.data());
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jptrs;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    jac[i].resize(static_cast<std::size_t>(kNumFitChannels * sizes[i]));
    jptrs.push_back(jac[i].data());
  }
  std::vector<double> r(kNumFitChannels);
  ASSERT_TRUE(cost.Evaluate(ptrs.data(), r.data(), jptrs.data()));
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[b][static_cast<std::size_t>(k)]));
      std::vector<double> rp(kNumFitChannels), rm(kNumFitChannels);
      x[b][static_cast<std::size_t>(k)] += h;
      cost.Evaluate(ptrs.data(), rp.data(), nullptr);
      x[b][static_cast<std::size_t>(k)] -= 2.0 * h;
      cost.Evaluate(ptrs.data(), rm.data(), nullptr);
      x[b][static_cast<std::size_t>(k)] += h;
      for (int c = 0; c < kNumFitChannels; ++c) {
        const double fd =
            (rp[static_cast<std::size_t>(c)] - rm[static_cast<std::size_t>(c)]) / (2.0 * h);
        const double ad = jac[b][static_cast<std::size_t>(c * sizes[b] + k)];
        EXPECT_NEAR(ad, fd, 1e-5 * std::max(1.0, std::abs(fd)))
            << "block " << b << " param " << k << " channel " << c;
      }
    }
  }
}

// Estimating a mean from an AR(1) series x_k = rho x_{k-1} + sqrt(1 - rho^2) e_k (unit variance):
// the variance of the sample mean is (1/N) (1 + rho) / (1 - rho) for N much larger than the
// correlation time; with the Bartlett taper over L lags it is (1/N) sum_{|tau| <= L} (1 - |tau| /
// (L + 1)) rho^|tau|.
// The unknowns' columns, counted by hand for three coefficients, the x and z accelerometer biases,
// the airspeed scale and the wind knots.
TEST(ResidualLayout, ColumnsFollowTheOneOrder) {
  ResidualLayout l;
  l.free_params = {kCL0, kCLalpha, kCD0};
  l.accel_axes = {true, false, true};
  l.airspeed_scale = true;
  EXPECT_EQ(l.CoefficientColumn(2), 2);
  EXPECT_EQ(l.AccelBiasColumn(0), 3);
  EXPECT_EQ(l.AccelBiasColumn(1), -1);
  EXPECT_EQ(l.AccelBiasColumn(2), 4);
  EXPECT_EQ(l.AirspeedScaleColumn(), 5);
  EXPECT_EQ(l.FirstWindColumn(), 6);
  EXPECT_EQ(l.WindColumn(2, 1), 6 + 3 * 2 + 1);
  l.airspeed_scale = false;
  l.accel_axes = {false, true, false};
  EXPECT_EQ(l.AirspeedScaleColumn(), -1);
  EXPECT_EQ(l.AccelBiasColumn(1), 3);
  EXPECT_EQ(l.FirstWindColumn(), 4);
}

TEST(ColouredResidualCovariance, MatchesAr1LongRunVariance) {
  // The Bartlett estimate has a relative standard deviation of about sqrt(4 lag / (3 n)): 2 % here,
  // so the 10 % tolerance is 5 sigma (with n = 20000 it was 1 sigma, and passed only for lucky draws).
  const int n = 500000;
  const double rho = 0.8;
  const int lag = 200;
  Rng rng(3, "ar1");
  Eigen::VectorXd r(n);
  double x = 0.0;
  for (int k = 0; k < n; ++k) {
    x = rho * x + std::sqrt(1.0 - rho * rho) * rng.Gaussian();
    r(k) = x;
  }
  // theta = mean: J = 1 (n x 1), C = 1 / n, A = 1, Z = J C A^T = 1 / n.
  const Eigen::MatrixXd z = Eigen::MatrixXd::Constant(n, 1, 1.0 / n);
  const Eigen::MatrixXd cov = ColouredResidualCovariance(z, r, n, 1, lag);
  double expected = 0.0;
  for (int tau = -lag; tau <= lag; ++tau)
    expected += (1.0 - std::abs(tau) / (lag + 1.0)) * std::pow(rho, std::abs(tau));
  expected /= n;
  EXPECT_NEAR(cov(0, 0) / expected, 1.0, 0.1);
  EXPECT_NEAR(expected * n, (1.0 + rho) / (1.0 - rho), 0.3);  // taper close to the untapered value
  // White limit: lag 0 gives s^2 Z^T Z.
  const Eigen::MatrixXd white = ColouredResidualCovariance(z, r, n, 1, 0);
  EXPECT_NEAR(white(0, 0), r.squaredNorm() / n / n, 1e-15);
}

TEST(ColouredResidualCovariance, CrossChannelTermsAndPriorRows) {
  // Two channels carrying the same white noise: the covariance of their sum's mean doubles.
  const int n = 5000;
  Rng rng(9, "cross");
  Eigen::VectorXd r(2 * n + 1);
  for (int k = 0; k < n; ++k) {
    const double e = rng.Gaussian();
    r(2 * k) = e;
    r(2 * k + 1) = e;
  }
  r(2 * n) = 0.0;  // one prior row
  Eigen::MatrixXd z = Eigen::MatrixXd::Constant(2 * n + 1, 1, 1.0 / (2.0 * n));
  z(2 * n, 0) = 0.5;
  const Eigen::MatrixXd cov = ColouredResidualCovariance(z, r, n, 2, 0);
  const double s2 = r.head(2 * n).squaredNorm() / (2.0 * n);
  EXPECT_NEAR(cov(0, 0), 4.0 * s2 * n / (4.0 * n * n) + 0.25, 1e-12);
}

}  // namespace
}  // namespace aerosens::identification
