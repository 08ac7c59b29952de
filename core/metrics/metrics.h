// Accuracy metrics of one wind estimator on one run (docs/method.md §9).
//
// Errors are estimate minus truth at the estimator's sample times; the truth is interpolated
// linearly in time (exact at the simulator's INS times, where truth is logged). Definitions (NED
// wind, m/s):
//   horizontal speed error  |W_h,est| - |W_h,true|            (|W_h| = sqrt(wn^2 + we^2))
//   direction error         wrap(atan2(we, wn)_est - atan2(we, wn)_true) to (-180, 180] deg
//   vertical error          wd_est - wd_true
//   bias_wn/we/wd           mean of each component's error (tells a model error from noise)
//   wind vector error       |W_est - W_true| (all three components: a small speed error with a
//                           large direction error shows here, not in the speed RMSE)
//   rmse_wn/we/wd           RMSE of each component's error
// RMSE = sqrt(mean of squared error). "true" is the total wind (profile + turbulence); the
// *_profile_* fields use the deterministic profile alone. Plain fields are over t >= t0 +
// settling_time_s (t0 = the first INS time of the log); *_all fields over the whole estimate.
// mean_alpha_deg, mean_CL and mean_CD are means over the settled samples of the estimate,
// true_mean_* of the truth at the same times. Samples where the estimate is not finite are left
// out. A series whose status is not "ok" gives NaN metrics with that status and reason; so does a
// series with no settled sample (status "no_data").
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/aircraft/aircraft.h"
#include "core/aircraft/parameters.h"
#include "core/estimation/nis_consistency.h"
#include "core/estimation/run_estimators.h"
#include "core/flight_log/flight_log.h"

namespace aerosens {

class ConfigNode;

struct MetricsOptions {
  double settling_time_s = 10.0;  // s, >= 0; samples before t0 + settling are excluded
  // The innovation-consistency verdict of the EKFs (core/estimation/nis_consistency.h), over the
  // same settled steps.
  NisConsistencyOptions consistency;
};

// Reads {settling_time_s}; unknown keys are InputErrors.
MetricsOptions ParseMetricsOptions(const ConfigNode& node);

struct WindMetrics {
  // Against the total true wind, after settling.
  double rmse_hspeed = 0.0;    // m/s
  double rmse_hdir_deg = 0.0;  // deg
  double rmse_vertical = 0.0;  // m/s
  // Against the profile, after settling.
  double rmse_profile_hspeed = 0.0;
  double rmse_profile_hdir_deg = 0.0;
  double rmse_profile_vertical = 0.0;
  // Whole run.
  double rmse_hspeed_all = 0.0;
  double rmse_hdir_deg_all = 0.0;
  double rmse_vertical_all = 0.0;
  double rmse_profile_hspeed_all = 0.0;
  double rmse_profile_hdir_deg_all = 0.0;
  double rmse_profile_vertical_all = 0.0;
  // Air data and coefficients, after settling.
  double mean_alpha_deg = 0.0;
  double mean_CL = 0.0;
  double mean_CD = 0.0;
  double true_mean_alpha_deg = 0.0;
  double true_mean_CL = 0.0;
  double true_mean_CD = 0.0;
  // Mean error of each component against the total wind, after settling, m/s.
  double bias_wn = 0.0;
  double bias_we = 0.0;
  double bias_wd = 0.0;
  // RMS of |W_est - W_true| (m/s): against the total wind and the profile, after settling and over
  // the whole run.
  double rmse_wind_vector = 0.0;
  double rmse_profile_wind_vector = 0.0;
  double rmse_wind_vector_all = 0.0;
  double rmse_profile_wind_vector_all = 0.0;
  // RMSE of each component against the total wind, after settling, m/s.
  double rmse_wn = 0.0;
  double rmse_we = 0.0;
  double rmse_wd = 0.0;
  // Innovation consistency of the estimator's filter (NaN for an estimator without one): mean NIS
  // over its expected value per sensor group after settling, and 1 when the verdict is
  // inconsistent, 0 when ok (its mean over seeds is the detection rate).
  double nis_ratio_gnss = 0.0;
  double nis_ratio_airspeed = 0.0;
  double nis_ratio_rates = 0.0;
  double nis_ratio_attitude = 0.0;
  double nis_ratio_accel = 0.0;
  double nis_inconsistent = 0.0;
  // The share of a lift error that the angle of attack takes: (mean estimated alpha - true mean
  // alpha) CLalpha / -(CL0 - true CL0), with the estimator model's CL0 and CLalpha and the truth
  // model's CL0 (log metadata truth_CL0). 1 when alpha absorbs the whole CL0 error, 0 when the
  // airspeed (dynamic pressure) does; NaN without a CL0 error or without the truth model.
  double lift_error_alpha_share = 0.0;
  // Coefficient offsets of an estimator with offset states (NaN otherwise, and for an offset it
  // does not estimate): the mean estimate after settling, its final 1-sigma, that sigma over the
  // prior's (near 1: the flight did not teach the filter the offset), and the true offset, truth
  // minus estimator model, when the log's metadata has the truth model (truth_<name>).
  double offset_CL0 = 0.0;
  double offset_CL0_sigma = 0.0;
  double offset_CL0_sigma_ratio = 0.0;
  double offset_CL0_true = 0.0;
  double offset_CD0 = 0.0;
  double offset_CD0_sigma = 0.0;
  double offset_CD0_sigma_ratio = 0.0;
  double offset_CD0_true = 0.0;
  double offset_CLalpha = 0.0;
  double offset_CLalpha_sigma = 0.0;
  double offset_CLalpha_sigma_ratio = 0.0;
  double offset_CLalpha_true = 0.0;
  double offset_Cm0 = 0.0;
  double offset_Cm0_sigma = 0.0;
  double offset_Cm0_sigma_ratio = 0.0;
  double offset_Cm0_true = 0.0;
  double offset_CYbeta = 0.0;
  double offset_CYbeta_sigma = 0.0;
  double offset_CYbeta_sigma_ratio = 0.0;
  double offset_CYbeta_true = 0.0;
  std::int64_t samples = 0;      // settled samples used
  std::int64_t samples_all = 0;  // samples used over the whole run
  std::string status = "ok";
  std::string reason;
  // "ok", "inconsistent: <groups>" (core/estimation/nis_consistency.h), or "" without a filter.
  std::string consistency;
};

// Metrics of `estimate` against `truth`. InputError when the truth stream is empty. The NIS fields
// are NaN and consistency empty: SetNisConsistency fills them for a filter's estimate.
WindMetrics ComputeWindMetrics(const EstimateSeries& estimate, const TruthStream& truth,
                               double t0_s, const MetricsOptions& options);

// The NIS fields and the consistency verdict of *m from a filter's verdict (nothing when the
// estimate's status is not ok).
void SetNisConsistency(const NisConsistency& consistency, WindMetrics* m);

// The offset fields of *m from the run's offset summaries and, where known, the truth model's
// values (`truth_params`, NaN where unknown) and the estimator model's.
void SetOffsetMetrics(const std::vector<OffsetSummary>& offsets,
                      const std::array<double, kNumParams>& truth_params,
                      const Aircraft& estimator_aircraft, WindMetrics* m);

// lift_error_alpha_share of *m (see WindMetrics); NaN when |CL0 error| < 1e-9 or a value is unknown.
void SetLiftErrorShare(const std::array<double, kNumParams>& truth_params,
                       const Aircraft& estimator_aircraft, WindMetrics* m);

// Small statistics helpers (exposed for tests and reports).
double Rmse(const std::vector<double>& errors);  // NaN when empty
double WrapDeg180(double angle_deg);             // to (-180, 180]

}  // namespace aerosens
