// Fit of the aerodynamic coefficients, jointly with the wind and optional sensor biases, to a
// flight log with Ceres (equation error on the measured outputs, residuals of
// identification/residuals.h), with standard errors, identifiability diagnostics and validation on
// a held-out part of the log.
//
//  - Unknowns: the free coefficients (ModelParameters indices; T_p included), the wind (fixed,
//    constant, or piecewise-linear in time), accelerometer biases per axis, an airspeed scale
//    factor. Bounds where physics demands them (fit_options.h DefaultBounds) and where the config
//    says.
//  - Covariance: C = (J^T J)^-1 at the solution from ceres::Covariance (SPARSE_QR; if the Jacobian
//  is
//    rank deficient, DENSE_SVD with null_space_rank = -1, i.e. a pseudo-inverse). Standard errors:
//    crb = sqrt(C_ii) (Cramer-Rao bound for the configured sigmas), white = s sqrt(C_ii) with
//    s^2 = r^T r / (m - p), and the coloured-residual correction Cov = C J^T R J C with R the
//    block-Toeplitz residual autocorrelation (Morelli & Klein, "Determining the accuracy of
//    maximum likelihood parameter estimates with colored residuals", NASA CR-194893, 1994; Klein &
//    Morelli 2006, §5.5 and §6.3; SIDPAC's r_colores), with a Bartlett taper over max_lag_s so the
//    estimate stays positive semi-definite (Newey & West, Econometrica 55, 1987).
//  - Identifiability (identification/identifiability.h): null directions of the scaled information
//    matrix, pairwise |correlation| above a threshold, relative standard error above a threshold;
//    each names the partner and the excitation that would separate them.
//  - Validation: the held-out data with the coefficients and biases frozen at the estimate and only
//    the wind re-fitted (the wind of another time window is a nuisance); per channel R^2 and
//    Theil's U.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "core/flight_log/flight_log.h"
#include "identification/fit_data.h"
#include "identification/fit_options.h"
#include "identification/residuals.h"

namespace aerosens::identification {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Wind as knots in time (one knot = constant wind; none = the fixed wind).
struct WindKnots {
  std::vector<double> t_s;
  std::vector<Vec3d> wind_ned;  // m/s
  Vec3d fixed_ned = Vec3d::Zero();

  // Index of the segment containing t (knot a) and the weight of knot a + 1.
  void Locate(double t, std::size_t* index, double* weight) const;
  Vec3d At(double t) const;
};

// Builds the knots of `model` over [t_begin, t_end] (initial values zero).
WindKnots MakeWindKnots(const WindFitOptions& options, double t_begin, double t_end);

// One estimated quantity: a free coefficient, a sensor bias, or the mean wind over the fitted
// window.
struct EstimatedQuantity {
  std::string name;  // "CL0", "T_p", "accel_bias_x", "airspeed_scale", "wind_n", "wind_e", "wind_d"
  std::string unit;
  double prior = kNaN;
  double estimate = kNaN;
  double std_error = kNaN;        // the reported one: coloured-corrected when enabled, else white
  double std_error_white = kNaN;  // s sqrt(C_ii)
  double std_error_crb = kNaN;    // sqrt(C_ii)
  double truth = kNaN;            // when known (truth aircraft given; mean true wind from the log)
  bool identified = true;         // false when an identifiability issue involves it
  bool at_bound = false;
};

enum class IssueKind { kRankDeficient, kHighCorrelation, kLargeRelativeError, kNoExcitation };

struct IdentifiabilityIssue {
  IssueKind kind = IssueKind::kHighCorrelation;
  std::vector<std::string> parameters;  // the quantity (and its partners) that are not separated
  double value = kNaN;                  // correlation, or relative standard error
  std::string message;                  // what is wrong, in one sentence
  std::string advice;                   // the excitation that would separate them
};

struct ChannelStats {
  int channel = 0;  // FitChannel
  std::size_t n = 0;
  double rms_residual = kNaN;  // physical units
  double r_squared = kNaN;     // 1 - SS_res / SS_tot about the measured mean
  double theil_u = kNaN;       // rms(pred - meas) / (rms(pred) + rms(meas)), 0 perfect, 1 useless
};

// Measured and predicted values per channel at the solution (physical units), for plots.
struct ResidualSeries {
  std::vector<double> t_s;
  std::array<std::vector<double>, kNumFitChannels> measured, predicted;
};

struct FitResult {
  Aircraft fitted;  // the prior with the free coefficients replaced
  std::vector<EstimatedQuantity> quantities;
  Eigen::MatrixXd correlation;  // among `quantities` (same order)
  WindKnots wind;               // fitted wind over the fit window
  WindModel wind_model = WindModel::kConstant;
  std::vector<IdentifiabilityIssue> issues;
  std::vector<std::string> warnings;  // data and excitation warnings, solver notes
  ChannelSet channels;
  std::vector<ChannelStats> fit_stats, validation_stats;
  ResidualSeries fit_series, validation_series;
  WindKnots validation_wind;
  std::vector<Vec3d> truth_wind_fit;  // true wind at the fit samples (empty without truth)
  FitDataReport data_report;
  AirborneSegments segments;  // of the log (FitFlightLog); the fit used those within its window
  std::size_t fit_samples = 0, validation_samples = 0;
  double fit_t_begin_s = 0.0, fit_t_end_s = 0.0;
  // Solver.
  std::string solver_brief;
  std::string termination;  // Ceres termination type
  int iterations = 0;
  double initial_cost = kNaN, final_cost = kNaN;
  // Covariance.
  int num_unknowns = 0;
  int rank = 0;  // numerical rank of the scaled information matrix
  bool rank_deficient = false;
  std::string covariance_method;    // "SPARSE_QR" or "DENSE_SVD (rank-deficient fallback)"
  double residual_variance = kNaN;  // s^2 (1 when the sigmas match the residuals)
  std::size_t num_residuals = 0;

  const EstimatedQuantity* Find(const std::string& name) const;
  bool Identified() const { return issues.empty(); }
};

// Fits prepared samples. `validation` may be null or empty (no validation). `truth` (may be null)
// fills the truth column of the coefficients. Progress lines go to `progress` (may be null).
// InputError: a free coefficient unused by the prior's model form or propulsion, an empty problem.
// JobError: the solve failed (the message holds Ceres's full report).
FitResult FitAerodynamicModel(const FitData& fit, const FitData* validation, const Aircraft& prior,
                              const FitOptions& options, const Aircraft* truth,
                              std::ostream* progress);

// The airborne segments of the log (options.segments; threshold default: the prior's
// DefaultAirborneAirspeed), PrepareFitData on those within the window, SplitFitData,
// DataVolumeWarnings, then FitAerodynamicModel. InputError when no segment qualifies.
FitResult FitFlightLog(const FlightLog& log, const Aircraft& prior, const FitOptions& options,
                       const Aircraft* truth, std::ostream* progress);

// Why the fitted aircraft must not be used as an estimator model, one line each (empty: it may):
// a free coefficient NOT IDENTIFIED ("CL0 is NOT IDENTIFIED"), a residual channel whose validation
// R^2 is negative, i.e. the fitted model predicts the held-out data worse than their mean
// ("validation R^2 of airspeed is -85.02"). `aerosens fit` writes no fitted file then, unless
// --allow-unidentified.
std::vector<std::string> UntrustworthyReasons(const FitResult& result);

// Evaluates every channel for the given parameters and wind over `data` (physical units).
ResidualSeries EvaluateSeries(const FitData& data, const Aircraft& aircraft, const WindKnots& wind,
                              const Vec3d& accel_bias, double airspeed_scale);
std::vector<ChannelStats> ComputeChannelStats(const ResidualSeries& series,
                                              const ChannelSet& channels);

}  // namespace aerosens::identification
