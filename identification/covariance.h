// Parameter covariance of a weighted least-squares fit with coloured (autocorrelated) residuals.
//
// For theta_hat = argmin |r(theta)|^2 with Jacobian J and C = (J^T J)^-1, theta_hat - theta is
// approximately -C J^T r, so Cov(theta_hat) = C J^T E[r r^T] J C. White residuals of variance s^2
// give s^2 C. With autocorrelated residuals, E[r r^T] is estimated as block-Toeplitz from the
// sample cross-correlations R_cd(tau) = (1/N) sum_k r_c(k) r_d(k + tau) of the output channels, as
// in Morelli & Klein (NASA CR-194893, 1994) and Klein & Morelli (2006, eq. 5.80 and §6.3), tapered
// with Bartlett weights 1 - |tau| / (L + 1) so the estimate is positive semi-definite (Newey & West
// 1987).
//
// Only selected linear combinations a_i^T theta are corrected (rows of A): Z = J C A^T turns the
// correction into Z^T R Z, which costs O(N L q channels^2) for q combinations and lags up to L.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace aerosens::identification {

using RowSparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// `z` (m x q) holds rows of Z = J C A^T; its first num_samples * num_channels rows are the sample
// residual blocks (sample-major, channel-minor), the remaining rows are white prior residuals of
// unit variance. `r` holds the residuals in the same order. Returns the q x q covariance of A
// theta_hat.
Eigen::MatrixXd ColouredResidualCovariance(const Eigen::MatrixXd& z, const Eigen::VectorXd& r,
                                           int num_samples, int num_channels, int max_lag);

// Sample cross-correlation R_cd(tau) for tau in [0, max_lag] of sample-major channel residuals;
// element [tau](c, d) = (1/N) sum_k r_c(k) r_d(k + tau).
std::vector<Eigen::MatrixXd> ResidualCrossCorrelation(const Eigen::VectorXd& r, int num_samples,
                                                      int num_channels, int max_lag);

}  // namespace aerosens::identification
