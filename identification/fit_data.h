// The samples an aerodynamic fit runs on, prepared from a FlightLog: one sample per (strided) INS
// epoch with the ground velocity and attitude (flight-path reconstruction or interpolation), the
// gyro rates, the measured specific force, the controls, the airspeed and the vanes interpolated to
// the INS time. Frames and units as in docs/method.md §1 (NED, body axes, radians, m/s, m/s^2).
//
// Bad input handling: an empty required stream is an InputError naming its CSV columns; rows with a
// non-finite value are skipped and counted per stream; a short log or one without excitation adds
// warnings that say why (FitDataReport).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/aircraft/aero_model.h"
#include "core/flight_log/flight_log.h"
#include "core/flight_log/flight_segments.h"
#include "core/math/types.h"
#include "identification/fit_options.h"

namespace aerosens::identification {

struct FitSample {
  double t_s = 0.0;
  Vec3d v_ground_ned = Vec3d::Zero();         // m/s
  Vec3d euler = Vec3d::Zero();                // rad, [psi, theta, phi]
  Mat3d r_body_ned = Mat3d::Identity();       // rotates NED vectors into body axes
  Vec3d omega_body = Vec3d::Zero();           // rad/s
  Vec3d omega_dot_body = Vec3d::Zero();       // rad/s^2 (only when the moment equations are used)
  Vec3d specific_force_body = Vec3d::Zero();  // m/s^2, measured
  Controls<double> controls;                  // rad, rad, 0..1
  double airspeed_m_s = 0.0;                  // m/s, measured
  double alpha_vane_rad = 0.0;                // rad (when FitData::has_vanes)
  double beta_vane_rad = 0.0;                 // rad (when FitData::has_vanes)
};

struct FitDataReport {
  std::size_t ins_rows = 0;           // INS rows in the log
  std::size_t skipped_ins_rows = 0;   // INS rows with a non-finite value
  std::size_t skipped_gnss_rows = 0;  // GNSS rows with a non-finite value
  std::size_t skipped_airspeed_rows = 0;
  std::size_t skipped_control_rows = 0;
  std::size_t skipped_vane_rows = 0;
  std::size_t outside_window = 0;  // INS epochs outside the window or not covered by GNSS/airspeed
  std::size_t samples = 0;         // samples kept
  std::string density_source;      // where the air density came from
  Vec3d reconstructed_gyro_bias_rad_s = Vec3d::Zero();  // from the flight-path reconstruction
  Vec3d reconstructed_accel_bias_m_s2 = Vec3d::Zero();
  std::vector<std::string> warnings;  // short log, no excitation, skipped rows: each says why
};

struct FitData {
  std::vector<FitSample> samples;
  double density_kg_m3 = 0.0;
  bool has_vanes = false;
  bool has_omega_dot = false;
  // Truth at the sample times when the log has it (simulated logs); empty otherwise.
  std::vector<Vec3d> truth_wind_ned;  // m/s, total wind
  FitDataReport report;

  double t_begin() const { return samples.empty() ? 0.0 : samples.front().t_s; }
  double t_end() const { return samples.empty() ? 0.0 : samples.back().t_s; }
};

// Prepares the samples of `log` within the options' window. Throws InputError for a log that cannot
// be fitted (a required stream empty or of inconsistent length, no density, vanes required but
// absent, fewer than 10 usable samples).
FitData PrepareFitData(const FlightLog& log, const FitOptions& options);
// The same for several windows (the airborne segments, each intersected with the options' window;
// a piece shorter than options.segments.min_duration_s is left out), joined in time order: each
// window is reconstructed and differentiated on its own, from its own slice of the log
// (SliceFlightLog), so nothing is interpolated across a gap. The report counts rows over the whole
// log (ins_rows, outside_window) and skipped rows within the windows. InputError when no piece
// remains.
FitData PrepareFitData(const FlightLog& log, const FitOptions& options,
                       const std::vector<TimeRange>& windows);
// The stream checks of PrepareFitData alone (InputError for an empty required stream or columns of
// different lengths), for callers that inspect the log before preparing it.
void CheckFitLog(const FlightLog& log, const FitOptions& options);

// Splits by time: the last `validation_fraction` of the window goes to *validation.
void SplitFitData(const FitData& all, double validation_fraction, FitData* fit,
                  FitData* validation);

// How much the data excite each regressor. Standard deviations are of 0.5 s bin means (2 s for the
// airspeed), so that white sensor noise does not count as excitation.
struct ExcitationSummary {
  double duration_s = 0.0;
  double elevator_std_deg = 0.0;
  double pitch_rate_std_deg_s = 0.0;
  double aileron_std_deg = 0.0;
  double roll_rate_std_deg_s = 0.0;
  double throttle_std = 0.0;
  double heading_span_deg = 0.0;  // range of the unwrapped yaw
  double max_bank_deg = 0.0;
  double airspeed_std_m_s = 0.0;

  // Thresholds below which a regressor counts as not excited.
  static constexpr double kMinDurationS = 30.0;
  static constexpr double kMinElevatorStdDeg = 0.5, kMinPitchRateStdDegS = 1.0;
  static constexpr double kMinAileronStdDeg = 0.5, kMinRollRateStdDegS = 2.0;
  static constexpr double kMinThrottleStd = 0.02;
  static constexpr double kMinHeadingSpanDeg = 90.0, kMinBankDeg = 10.0;
  static constexpr double kMinAirspeedStdMS = 0.25;

  bool pitch_excited() const {
    return elevator_std_deg >= kMinElevatorStdDeg || pitch_rate_std_deg_s >= kMinPitchRateStdDegS;
  }
  bool roll_excited() const {
    return aileron_std_deg >= kMinAileronStdDeg || roll_rate_std_deg_s >= kMinRollRateStdDegS;
  }
  bool throttle_excited() const { return throttle_std >= kMinThrottleStd; }
  bool heading_changed() const { return heading_span_deg >= kMinHeadingSpanDeg; }
  bool banked() const { return max_bank_deg >= kMinBankDeg; }
};

ExcitationSummary SummarizeExcitation(const FitData& data);

// Warnings about the amount of data for the chosen unknowns: a short log, too few residuals per
// unknown. What the flight did not excite is an identifiability issue (ExcitationIssues of
// identification/identifiability.h), not a warning, so that it marks what it names.
std::vector<std::string> DataVolumeWarnings(const FitData& data, const FitOptions& options);

}  // namespace aerosens::identification
