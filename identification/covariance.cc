#include "identification/covariance.h"

#include <algorithm>

namespace aerosens::identification {

std::vector<Eigen::MatrixXd> ResidualCrossCorrelation(const Eigen::VectorXd& r, int num_samples,
                                                      int num_channels, int max_lag) {
  const int lags = std::max(0, std::min(max_lag, num_samples - 1));
  std::vector<Eigen::MatrixXd> out(static_cast<std::size_t>(lags + 1),
                                   Eigen::MatrixXd::Zero(num_channels, num_channels));
  const auto at = [&](int k, int c) { return r(static_cast<Eigen::Index>(k) * num_channels + c); };
  for (int tau = 0; tau <= lags; ++tau) {
    Eigen::MatrixXd& m = out[static_cast<std::size_t>(tau)];
    for (int k = 0; k + tau < num_samples; ++k) {
      for (int c = 0; c < num_channels; ++c) {
        const double rc = at(k, c);
        for (int d = 0; d < num_channels; ++d) m(c, d) += rc * at(k + tau, d);
      }
    }
    m /= static_cast<double>(num_samples);
  }
  return out;
}

Eigen::MatrixXd ColouredResidualCovariance(const Eigen::MatrixXd& z, const Eigen::VectorXd& r,
                                           int num_samples, int num_channels, int max_lag) {
  const Eigen::Index q = z.cols();
  const int lags = std::max(0, std::min(max_lag, num_samples - 1));
  const std::vector<Eigen::MatrixXd> corr =
      ResidualCrossCorrelation(r, num_samples, num_channels, lags);
  // Tapered correlation g[c][d][tau + lags] = w(tau) R_cd(tau) for tau in [-lags, lags]; R_cd(-tau)
  // = R_dc(tau).
  const std::size_t taps = static_cast<std::size_t>(2 * lags + 1);
  std::vector<double> g(static_cast<std::size_t>(num_channels * num_channels) * taps);
  for (int c = 0; c < num_channels; ++c) {
    for (int d = 0; d < num_channels; ++d) {
      for (int tau = -lags; tau <= lags; ++tau) {
        const double w = 1.0 - static_cast<double>(std::abs(tau)) / static_cast<double>(lags + 1);
        const Eigen::MatrixXd& rt = corr[static_cast<std::size_t>(std::abs(tau))];
        g[(static_cast<std::size_t>(c * num_channels + d)) * taps +
          static_cast<std::size_t>(tau + lags)] = w * (tau >= 0 ? rt(c, d) : rt(d, c));
      }
    }
  }
  // Rows of Z as contiguous columns of Z^T.
  const Eigen::MatrixXd zt = z.transpose();
  const double* zp = zt.data();
  const auto col = [&](Eigen::Index row) { return zp + row * q; };
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(q, q);
  Eigen::VectorXd y(q);
  // cov = sum_k sum_c Z(k, c)^T y_c(k), y_c(k) = sum_d sum_tau g_cd(tau) Z(k + tau, d).
  for (int k = 0; k < num_samples; ++k) {
    const int lo = std::max(-lags, -k);
    const int hi = std::min(lags, num_samples - 1 - k);
    for (int c = 0; c < num_channels; ++c) {
      y.setZero();
      double* yp = y.data();
      for (int d = 0; d < num_channels; ++d) {
        const double* gcd = &g[static_cast<std::size_t>(c * num_channels + d) * taps +
                               static_cast<std::size_t>(lags)];
        for (int tau = lo; tau <= hi; ++tau) {
          const double coef = gcd[tau];
          const double* zr = col(static_cast<Eigen::Index>(k + tau) * num_channels + d);
          for (Eigen::Index i = 0; i < q; ++i) yp[i] += coef * zr[i];
        }
      }
      const double* zk = col(static_cast<Eigen::Index>(k) * num_channels + c);
      for (Eigen::Index j = 0; j < q; ++j) {
        for (Eigen::Index i = 0; i < q; ++i) cov(i, j) += zk[i] * yp[j];
      }
    }
  }
  // White prior rows of unit variance.
  const Eigen::Index first_prior = static_cast<Eigen::Index>(num_samples) * num_channels;
  for (Eigen::Index i = first_prior; i < z.rows(); ++i)
    cov.noalias() += z.row(i).transpose() * z.row(i);
  return 0.5 * (cov + cov.transpose());
}

}  // namespace aerosens::identification
