// Sensitivity estimators of the sweep analysis.
//
// - Summarize: mean, sample standard deviation (n - 1) and the two-sided Student-t confidence
//   interval of the mean, mean +- t_{(1+c)/2, n-1} sd / sqrt(n), of one metric over the seeds of a
//   design point.
// - Morris (Morris 1991; Campolongo, Cariboni & Saltelli 2007): from the elementary effects
//   EE_i = (y(x + Delta e_i) - y(x)) / (+-Delta) of factor i (in the unit hypercube, so an effect
//   is per full range of the factor), mu = mean EE, mu* = mean |EE|, sigma = sd of EE (n - 1), and
//   a bootstrap confidence half-width of mu*.
// - Sobol (Saltelli scheme, N base rows): with f_A, f_B, f_ABi the outputs at A_j, B_j, AB_j^(i),
//   f0 the mean of every output of the design (A, B and all AB) and V the variance of [f_A, f_B]
//   (2N values, 1/(2N) normalisation):
//     first order  S_i  = mean_j (f_B - f0) (f_ABi - f_A) / V   (Saltelli et al. 2010, Table 2 (b),
//                                                               on centred outputs, as SALib)
//     total        ST_i = mean_j (f_A - f_ABi)^2 / (2 V)         (Jansen 1999; Saltelli 2010 (f))
//   with bootstrap confidence intervals over the N rows (B resamples with replacement, seeded): the
//   half-width z_{(1+c)/2} * sd of the bootstrap estimates (as SALib), and the percentile
//   interval. An output whose sd is below 1e-9 of its magnitude has undefined (NaN) indices.
// - Regression (any design, e.g. lhs and grid; Saltelli et al. 2008 §1.2.5; Marino et al. 2008):
//   standardized regression coefficients SRC_i of the least-squares fit of the standardized output
//   on the standardized factors, with its R^2 (the share of the variance a linear summary
//   explains); partial rank correlation coefficients PRCC_i, the correlation of the residuals of
//   rank(x_i) and rank(y) after a linear regression on the ranks of the other factors (average
//   ranks for ties), with the R^2 of the rank fit; percentile bootstrap intervals over the points.
#pragma once

#include <cstdint>
#include <vector>

#include "sweeps/designs.h"

namespace aerosens::sweeps {

struct SampleSummary {
  int n = 0;          // number of values
  double mean = 0;    // NaN when n == 0
  double sd = 0;      // sample standard deviation; NaN when n < 2
  double ci_low = 0;  // confidence interval of the mean; NaN when n < 2
  double ci_high = 0;
};

SampleSummary Summarize(const std::vector<double>& values, double confidence = 0.95);

struct MorrisIndices {
  int num_effects = 0;
  double mu = 0;
  double mu_star = 0;
  double sigma = 0;         // NaN when fewer than 2 effects
  double mu_star_conf = 0;  // bootstrap half-width of mu*; NaN when fewer than 2 effects
};

// Elementary effects [factor][effect] of a Morris design (MakeMorrisDesign tags and values) with
// outputs y per point; an effect touching a NaN output is skipped. delta = MorrisDelta(levels); the
// sign of each step is that of the factor's value change.
std::vector<std::vector<double>> MorrisElementaryEffects(
    const std::vector<PointTag>& tags, const std::vector<std::vector<double>>& values,
    const std::vector<double>& y, int num_factors, double delta);

// Indices of one factor from its elementary effects.
MorrisIndices MorrisFromEffects(const std::vector<double>& effects, int bootstrap_samples,
                                double confidence, std::uint64_t seed);

struct SobolIndices {
  double s1 = 0, s1_conf = 0, s1_low = 0, s1_high = 0;
  double st = 0, st_conf = 0, st_low = 0, st_high = 0;
};

struct SobolResult {
  int num_rows = 0;            // N used
  double mean = 0;             // f0 over [f_A, f_B]
  double variance = 0;         // V
  bool zero_variance = false;  // the output does not vary: every index NaN
  std::vector<SobolIndices> factors;
};

// y_a, y_b: N outputs; y_ab[i]: N outputs of AB^(i). Rows must be complete (no NaN): the caller
// drops rows with a failed run and reports how many. bootstrap_samples = 0 gives NaN intervals.
SobolResult AnalyzeSobol(const std::vector<double>& y_a, const std::vector<double>& y_b,
                         const std::vector<std::vector<double>>& y_ab, int bootstrap_samples,
                         double confidence, std::uint64_t seed);

struct RegressionIndices {
  double src = 0, src_low = 0, src_high = 0;
  double prcc = 0, prcc_low = 0, prcc_high = 0;
};

struct RegressionResult {
  int num_points = 0;
  double r2 = 0;       // of the linear fit on the standardized values
  double r2_rank = 0;  // of the linear fit on the ranks
  std::vector<RegressionIndices> factors;
};

// x[point][factor] (num_factors values each), y[point] (finite; the caller drops points without an
// ok run). Fewer points than factors + 2 (none at all included), or a factor or output that does
// not vary, gives NaN for what cannot be computed.
RegressionResult AnalyzeRegression(const std::vector<std::vector<double>>& x,
                                   const std::vector<double>& y, int num_factors,
                                   int bootstrap_samples, double confidence, std::uint64_t seed);

}  // namespace aerosens::sweeps
