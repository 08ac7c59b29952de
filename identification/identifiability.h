// Identifiability diagnostics of a fit: which estimated quantities the data do not determine, with
// which partner, and what flight-test excitation would separate them (Klein & Morelli, "Aircraft
// System Identification", 2006, §5.4 data collinearity and ch. 9 input design).
//
// Three tests, each giving an IdentifiabilityIssue:
//  - rank deficiency: an eigenvector of the information matrix scaled to unit diagonal whose
//  eigenvalue
//    is below rank_tolerance times the largest; the quantities with a large share of it are not
//    separately determined;
//  - |correlation| > correlation_threshold between two quantities;
//  - relative standard error (standard error / |estimate|) > relative_error_threshold (coefficients
//  and
//    biases; the mean wind components are judged on an absolute 0.5 m/s instead).
// and a fourth from the flight itself (ExcitationSummary): an intercept and its slope, a control or
// rate derivative, thrust against drag, an airspeed scale against the horizontal wind, when the
// regressor that separates them was not excited. The covariance alone cannot see this case: in
// level flight the computed alpha still varies with the unmodelled turbulence (errors in
// variables), which the Jacobian mistakes for excitation and which biases the slope towards zero.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "identification/fit.h"
#include "identification/fit_data.h"
#include "identification/fit_options.h"

namespace aerosens {

// One null direction of the information matrix, expressed on the estimated quantities: (name,
// share) with shares summing to 1 (a wind component's share collects all of its knots).
using NullDirection = std::vector<std::pair<std::string, double>>;

// The excitation that separates quantity `a` from quantity `b` (names as in EstimatedQuantity).
std::string ExcitationAdvice(const std::string& a, const std::string& b);

// Runs the three tests, fills `quantities[i].identified`, and returns the issues (rank deficiency
// first, then correlations by decreasing |rho|, then relative errors).
std::vector<IdentifiabilityIssue> AnalyzeIdentifiability(
    std::vector<EstimatedQuantity>* quantities, const Eigen::MatrixXd& correlation,
    const std::vector<NullDirection>& null_directions, const IdentifiabilityOptions& options);

// Issues of the fourth kind; marks the quantities involved as not identified. `vanes_used`: the fit
// had alpha/beta vane residuals (they measure the vertical wind's effect on alpha directly).
std::vector<IdentifiabilityIssue> ExcitationIssues(const ExcitationSummary& excitation,
                                                   bool vanes_used,
                                                   std::vector<EstimatedQuantity>* quantities);

// "rank deficiency", "high correlation", "large relative error", "insufficient excitation"
std::string IssueKindName(IssueKind kind);

}  // namespace aerosens
