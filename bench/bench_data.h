// Inputs shared by the benchmarks of aerosens_bench: the steady scenario of docs/method.md §5
// (configs/scenarios/steady.yaml, 90 s at 1 kHz, INS and airspeed at 100 Hz, GNSS at 10 Hz)
// simulated once with seed 1, and the per-step filter inputs taken from its log, so that the filter
// benchmarks time the filter and not the log look-ups.
//
// Each filter step k (INS time t_k) holds what RunEkf (core/estimation/run_estimators.h) feeds the
// filter at that step: the prediction interval and controls, the INS rates, attitude and specific
// force, the airspeed sample and, every tenth step, the GNSS velocity. The filter is started from
// the truth at the first INS sample and warmed up for kWarmupSteps steps before any timing, so that
// the covariance is the filter's steady one. The offsets filter (EkfT<2>, the default CL0 and CD0
// offsets of OffsetOptions) is prepared the same way, its offsets starting at zero.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "core/estimation/ekf.h"
#include "core/estimation/estimator_options.h"
#include "core/flight_log/flight_log.h"
#include "core/math/types.h"
#include "core/sim/scenario.h"

namespace aerosens::bench {

// Steps of filter warm-up before the timed steps (10 s at 100 Hz).
inline constexpr std::size_t kWarmupSteps = 1000;

struct EkfStepInput {
  double dt_s = 0.01;       // s, t_k - t_{k-1}
  Controls<double> u_prev;  // controls held over the prediction
  Controls<double> u;       // controls at t_k
  Vec3d rates_rad_s = Vec3d::Zero();
  Vec3d euler_rad = Vec3d::Zero();  // [psi, theta, phi]
  Vec3d specific_force_m_s2 = Vec3d::Zero();
  bool has_airspeed = false;
  double airspeed_m_s = 0.0;
  bool has_gnss = false;
  Vec3d gnss_ned_m_s = Vec3d::Zero();
};

struct PreparedFlight {
  Scenario scenario;
  FlightLog log;
  Aircraft estimator_aircraft;
  EstimatorOptions options;
  double rho_kg_m3 = 1.225;
  // steps[0] is the INS sample the filter starts from (its inputs other than the state are unused).
  std::vector<EkfStepInput> steps;
  StateVector x0 = StateVector::Zero();
  // The filter after kWarmupSteps steps; the benchmarks copy it and go on from step kWarmupSteps
  // + 1.
  std::unique_ptr<Ekf> warm_ekf;
  // The same for the filter with the two default offset states.
  std::unique_ptr<EkfT<2>> warm_offsets_ekf;
};

// The prepared flight, built on first use (about a second) and then shared read-only.
const PreparedFlight& Prepared();

// The update half of a step: BeginUpdate, the fusions, EndStep. GNSS rows only when `gnss`.
template <int K>
bool EkfUpdate(const EkfStepInput& in, bool gnss, EkfT<K>* ekf) {
  ekf->BeginUpdate(in.u);
  ekf->FuseRates(in.rates_rad_s);
  ekf->FuseAttitude(in.euler_rad);
  if (in.has_airspeed) ekf->FuseAirspeed(in.airspeed_m_s);
  if (gnss) ekf->FuseGnss(in.gnss_ned_m_s);
  ekf->FuseAccelerometer(in.specific_force_m_s2);
  return ekf->EndStep();
}

// A filter step: Predict, BeginUpdate, the rows of every sensor with a sample, EndStep. Returns
// false when the filter diverged.
template <int K>
bool EkfFullStep(const EkfStepInput& in, EkfT<K>* ekf) {
  ekf->Predict(in.dt_s, in.u_prev);
  return EkfUpdate(in, in.has_gnss, ekf);
}

// Minor page faults of this process so far (getrusage): pages touched for the first time.
std::int64_t MinorPageFaults();

// The scenario file the benchmarks fly (absolute path in the source tree).
std::string SteadyScenarioPath();

}  // namespace aerosens::bench
