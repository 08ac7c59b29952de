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

namespace aerosens::identification {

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

// One gap in the flight's excitation: why, and the estimated quantities it leaves undetermined
// (names as in EstimatedQuantity, only those the options estimate). The one source of both the
// excitation warnings and the NOT IDENTIFIED marks they imply, so a warning never names a quantity
// the table calls ok.
struct ExcitationGap {
  std::string why;     // "no pitch excitation (elevator std 0.12 deg, pitch-rate std 0.30 deg/s)"
  std::string effect;  // "level flight holds alpha nearly constant, so intercepts and slopes"
  std::vector<std::string> quantities;  // "CL0", "CLalpha"
  std::string remedy;                   // "add elevator doublets, 3-2-1-1 or multisine inputs"
  // "<why>: <effect> (<quantities>) are not separated by the data; <remedy>"
  std::string Message() const;
};

// The gaps of a flight for the options' unknowns. `vanes_used`: the fit has alpha/beta vane
// residuals (they measure the vertical wind's effect on alpha directly). A gap that leaves none of
// the estimated quantities undetermined is not reported.
std::vector<ExcitationGap> FindExcitationGaps(const ExcitationSummary& excitation,
                                              const FitOptions& options, bool vanes_used);

// Issues of the fourth kind, one per excitation gap of `data`; marks its quantities as not
// identified.
std::vector<IdentifiabilityIssue> ExcitationIssues(const FitData& data, const FitOptions& options,
                                                   std::vector<EstimatedQuantity>* quantities);

// "rank deficiency", "high correlation", "large relative error", "insufficient excitation"
std::string IssueKindName(IssueKind kind);

}  // namespace aerosens::identification
