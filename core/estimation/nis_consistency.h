// Consistency of the EKF's innovations: does the filter's model explain the measurements?
//
// For each sensor group g (gnss, airspeed, rates, attitude, accel) the normalised innovation squared
// of a fusion has expected value m_g, the group's number of rows, when the filter is consistent
// (Bar-Shalom, Li and Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001,
// §5.4). The ratio r_g = mean NIS / m_g is 1 for a consistent filter; a wrong aerodynamic model
// leaves a bias in the accelerometer and airspeed innovations, which raises it.
//
// The innovations of one run are strongly autocorrelated (turbulence is coloured, the states
// follow a model error slowly), so a chi-square test with the raw number of samples (9,000 over a
// 90 s flight) would reject every run. The test here uses batch means: the fused samples after the
// start time are cut into `batches` contiguous batches of equal count, and the standard error of
// the mean ratio is the standard deviation of the batch ratios over sqrt(batches), which stays
// valid as long as a batch is longer than the innovations' correlation time.
//
// The verdict is one-sided, since only an excess of NIS points at a model error (a ratio below 1 is a
// conservative tuning, not a wrong model): group g is inconsistent when
//   r_g - 1 > max(z * se_g, min_excess).
// The run is "inconsistent: <groups>" when any group is, otherwise "ok".
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/estimation/ekf.h"

namespace aerosens {

// Rows of one fusion of each sensor group, the expected NIS of a consistent filter.
inline constexpr std::array<int, kNumEkfSensors> kEkfSensorRows = {3, 1, 3, 3, 3};

struct NisConsistencyOptions {
  int batches = 16;          // batch means for the standard error, >= 2
  double z = 3.0;            // one-sided threshold in standard errors, > 0
  double min_excess = 0.15;  // smallest excess of the ratio over 1 that is flagged, >= 0
  double window_s = 10.0;    // s, trailing window of the ratio over time (WindowedNisRatio), > 0
};

struct NisConsistency {
  std::array<double, kNumEkfSensors> ratio;     // mean NIS / rows after the start; NaN if none
  std::array<double, kNumEkfSensors> ratio_se;  // batch-means standard error of the ratio
  std::array<bool, kNumEkfSensors> inconsistent;
  std::string verdict;  // "ok", "inconsistent: airspeed, accel", or "no_data"
};

// The verdict from the per-step NIS of a run (`nis[g][k]` at time t[k], NaN when the group was
// not fused at step k), over the steps with t >= t_start_s.
NisConsistency AssessNisConsistency(const std::vector<double>& t,
                                    const std::array<std::vector<double>, kNumEkfSensors>& nis,
                                    double t_start_s, const NisConsistencyOptions& options);

// Trailing-window ratio of one group over time: at each step, the mean NIS / rows of the fusions
// in (t_k - window_s, t_k]; NaN before the first fusion. O(1) per step. *out is resized to t.size().
void WindowedNisRatio(const std::vector<double>& t, const std::vector<double>& nis, int rows,
                      double window_s, std::vector<double>* out);

}  // namespace aerosens
