// Runs the wind estimators of aerosens on a flight log: the aerodynamic-model EKF (docs/method.md §6),
// its AMAE-smoothed output (§7), the direct calculation with vanes (§8), and the EKF with
// coefficient-offset states with its AMAE output (docs/method.md §6.2; a separate filter, so the
// plain EKF's results do not depend on it). The log may be simulated or real; truth columns are
// never read here.
//
// Inputs taken from the log: the INS stream defines the filter steps (times t_k, dt = t_k -
// t_{k-1}); GNSS and airspeed samples are fused at the first INS step at or after their timestamp,
// at any rate, with irregular timestamps and dropouts; controls are sample-and-hold at INS times
// (the latest control sample at or before t_k). Air density: the log's metadata `density_kg_m3`
// when present, otherwise ISA at EkfOptions::altitude_m.
//
// Bad input: a log without INS, GNSS, airspeed or control samples is an InputError naming the
// missing stream; fewer than kMinInsSamples usable INS samples is an InputError. Non-finite
// measurement values are skipped and counted (EkfDiagnostics), never propagated; INS samples with a
// non-finite or non-increasing timestamp are skipped and counted; a non-finite control value holds
// the previous one.
//
// Output series are at the INS times from the step at which the filter was initialised (the first
// INS sample with a GNSS and an airspeed sample at or before it). A diverged EKF stops there: its
// series end at the last healthy step and its status is "diverged" with a reason.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "core/estimation/ekf.h"
#include "core/estimation/estimator_options.h"
#include "core/flight_log/flight_log.h"

namespace aerosens {

inline constexpr std::size_t kMinInsSamples = 10;

// One estimator's time series (NED wind, air data and aerodynamic coefficients of its estimate).
struct EstimateSeries {
  std::string status = "ok";        // "ok", "diverged" or "unavailable" (e.g. no vanes for direct)
  std::string reason;               // empty when ok
  std::vector<double> t;            // s
  std::vector<double> wn, we, wd;   // m/s, wind NED
  std::vector<double> airspeed;     // m/s
  std::vector<double> alpha, beta;  // rad
  std::vector<double> cl, cd;       // -, from the estimator's aerodynamic model

  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &wn, &we, &wd, &airspeed, &alpha, &beta, &cl, &cd}; }
  void Reserve(std::size_t n);
  void Clear();
};

// EKF internals: the posterior state, wind sigmas and NIS per step, and run-level counts.
struct EkfDiagnostics {
  std::vector<double> u, v, w;                       // m/s
  std::vector<double> p, q, r;                       // rad/s
  std::vector<double> psi, theta, phi;               // rad
  std::vector<double> sigma_wn, sigma_we, sigma_wd;  // m/s, sqrt of the wind variances
  // NIS per sensor and step; NaN when the sensor was not fused at that step.
  std::array<std::vector<double>, kNumEkfSensors> nis;

  // Run-level: mean NIS per sensor (expected value = rows per fusion: gnss 3, airspeed 1, rates 3,
  // attitude 3, accel 3), fusions per sensor, measurement rows skipped as non-finite per sensor.
  std::array<double, kNumEkfSensors> mean_nis{};
  std::array<std::int64_t, kNumEkfSensors> fusions{};
  std::array<std::int64_t, kNumEkfSensors> skipped_rows{};
  std::int64_t skipped_ins_samples = 0;  // non-finite or non-increasing INS timestamps
  std::int64_t held_controls = 0;        // non-finite control values replaced by the previous one
  std::int64_t steps = 0;                // filter steps run (after initialisation)
  double rho_kg_m3 = 0.0;                // air density used
  std::string rho_source;  // "log metadata density_kg_m3" or "ISA at altitude_m = ..."

  // The per-step vectors except nis.
  auto StateSeries() {
    return std::array{&u, &v, &w, &p, &q, &r, &psi, &theta, &phi, &sigma_wn, &sigma_we, &sigma_wd};
  }
  // Back to the default state, keeping the vectors' capacity.
  void Reset();
};

// One offset state of the offsets filter over time (at the times of its EstimateSeries).
struct OffsetSeries {
  std::string name;           // the coefficient, e.g. "CL0"
  double prior_sigma = 0.0;   // initial_sigma of the config
  std::vector<double> value;  // estimate of the offset (truth minus the estimator's model)
  std::vector<double> sigma;  // 1-sigma, sqrt of its variance in P

  std::size_t size() const { return value.size(); }
};

struct Estimates {
  EstimateSeries direct;
  EstimateSeries ekf;
  EstimateSeries ekf_amae;
  EkfDiagnostics ekf_diagnostics;
  // The EKF with offset states ("unavailable" with a reason when the offsets are disabled), its
  // AMAE output, its diagnostics and one series per offset state in the canonical order of
  // kOffsetCoefficients (empty when disabled).
  EstimateSeries ekf_offsets;
  EstimateSeries ekf_offsets_amae;
  EkfDiagnostics ekf_offsets_diagnostics;
  std::vector<OffsetSeries> offsets;
};

// The run of one offset, for metrics: the mean estimate over the samples at or after t_settled_s
// (in the log's time, e.g. the first INS time plus the settling time; NaN without samples), the
// last 1-sigma and the prior's.
struct OffsetSummary {
  std::string name;
  double mean_after_settling = 0.0;
  std::size_t samples_after_settling = 0;
  double final_sigma = 0.0;
  double prior_sigma = 0.0;
};
std::vector<OffsetSummary> SummariseOffsets(const Estimates& estimates, double t_settled_s);

// Air density for a log: metadata density_kg_m3 (InputError if present but not a positive number),
// else ISA at options.altitude_m. *source (optional) receives a description.
double EstimatorAirDensity(const FlightLog& log, const EkfOptions& options,
                           std::string* source = nullptr);

// Throws InputError naming the first required stream or column that is missing or empty (ins, gnss,
// airspeed, controls), or when the log is too short.
void CheckEstimatorInputs(const FlightLog& log);

// The EKF into *ekf and *diagnostics (their previous content is replaced; their buffers are
// reused).
void RunEkf(const FlightLog& log, const Aircraft& estimator_aircraft, const EkfOptions& options,
            EstimateSeries* ekf, EkfDiagnostics* diagnostics);
// The EKF with the offset states of `offsets` (offsets.Count() in 1..5; InputError otherwise) into
// *ekf, *diagnostics and *offset_series (one per offset state), reusing their buffers. The state
// is integrated as offsets.state_integration says (the covariance in the steps of
// options.max_prediction_step_s, as the plain filter's).
void RunEkfOffsets(const FlightLog& log, const Aircraft& estimator_aircraft,
                   const EkfOptions& options, const OffsetOptions& offsets, EstimateSeries* ekf,
                   EkfDiagnostics* diagnostics, std::vector<OffsetSeries>* offset_series);
// AMAE applied to an EKF series (same times; the sample period is the median INS interval).
EstimateSeries RunAmae(const EstimateSeries& ekf, const AmaeOptions& options);
void RunAmaeInto(const EstimateSeries& ekf, const AmaeOptions& options, EstimateSeries* out);

// All estimators. The direct calculation is "unavailable" when the log has no vanes or when
// disabled; ekf_offsets and ekf_offsets_amae are "unavailable" when the offsets are disabled.
// RunEstimatorsInto reuses the buffers of *out: a caller that runs many logs (a sweep thread) keeps
// one Estimates and, once its vectors are large enough, allocates nothing per run and keeps the
// output buffers in cache.
Estimates RunEstimators(const FlightLog& log, const Aircraft& estimator_aircraft,
                        const EstimatorOptions& options);
void RunEstimatorsInto(const FlightLog& log, const Aircraft& estimator_aircraft,
                       const EstimatorOptions& options, Estimates* out);

}  // namespace aerosens
