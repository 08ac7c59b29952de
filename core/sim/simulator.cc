#include "core/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atmosphere/isa.h"
#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/common/version.h"
#include "core/math/rotations.h"
#include "core/sensors/sensors.h"
#include "core/sim/autopilot.h"
#include "core/sim/maneuvers.h"
#include "core/sim/truth_dynamics.h"
#include "core/wind/wind_field.h"

namespace aerosens {
namespace {

constexpr double kMinAirspeedFraction = 0.3;  // divergence: airspeed below 30 % of the set point

// Empties the metadata and every stream of `log`; the vectors keep their capacity.
void ClearKeepingCapacity(FlightLog* log) {
  log->metadata.clear();
  for (auto* v : log->ins.Columns()) v->clear();
  for (auto* v : log->gnss.Columns()) v->clear();
  for (auto* v : log->airspeed.Columns()) v->clear();
  for (auto* v : log->controls.Columns()) v->clear();
  for (auto* v : log->vanes.Columns()) v->clear();
  for (auto* v : log->truth.Columns()) v->clear();
  for (auto* v : log->autopilot_wind.Columns()) v->clear();
  for (auto* v : log->flight_state.Columns()) v->clear();
}

}  // namespace

FlightLog Simulate(const Scenario& scenario, std::uint64_t seed, SimulationSummary* summary) {
  FlightLog log;
  SimulateInto(scenario, seed, &log, summary);
  return log;
}

void SimulateInto(const Scenario& scenario, std::uint64_t seed, FlightLog* log_out,
                  SimulationSummary* summary) {
  const SimOptions& sim = scenario.sim;
  const std::string context = "scenario '" + scenario.name + "'";
  ValidateSimOptions(sim, context + " sim");
  const Aircraft& aircraft = scenario.truth_aircraft;

  const std::int64_t num_steps = std::llround(sim.duration_s / sim.dt_s);
  const double dt = sim.dt_s;
  WindField wind(scenario.wind, sim.airspeed_m_s, sim.altitude_m, dt, seed);
  SensorSuite sensors(scenario.sensors, seed, dt);
  Vec3d wind_ned, profile_ned;
  wind.Step(0, &wind_ned, &profile_ned);

  // Trim at the air-relative flight-path angle that makes the ground track level in the initial
  // profile wind's vertical component.
  TrimOptions trim_options;
  trim_options.flight_path_angle_rad =
      std::asin(std::clamp(profile_ned(2) / sim.airspeed_m_s, -0.5, 0.5));
  const TrimResult trim =
      TrimStraightLevel(aircraft, sim.airspeed_m_s, sim.altitude_m, sim.heading_rad, trim_options);
  if (!trim.ok()) throw JobError(context + ": " + trim.message);

  const TruthDynamics dynamics(aircraft);
  TruthDensity density(dynamics.options());
  Autopilot autopilot(scenario.autopilot, aircraft, trim, dt);
  const ManeuverSchedule maneuvers(scenario.maneuvers);

  ClearKeepingCapacity(log_out);
  FlightLog& log = *log_out;
  log.metadata["scenario"] = scenario.name;
  log.metadata["seed"] = std::to_string(seed);
  log.metadata["aerosens_version"] = Version();
  log.metadata["git_revision"] = GitRevision();
  log.metadata["aircraft"] = aircraft.name;
  log.metadata["density_kg_m3"] = FormatDouble(IsaDensity(sim.altitude_m));
  log.metadata["altitude_m"] = FormatDouble(sim.altitude_m);
  log.metadata["airspeed_m_s"] = FormatDouble(sim.airspeed_m_s);
  log.metadata["sim_dt_s"] = FormatDouble(dt);
  log.metadata["duration_s"] = FormatDouble(static_cast<double>(num_steps) * dt);
  log.metadata["wind_profile"] = WindProfileTypeName(scenario.wind.profile.type);
  if (sim.metrics_start_s > 0.0)
    log.metadata["metrics_start_s"] = FormatDouble(sim.metrics_start_s);
  // The truth model's parameters, so that an evaluation knows the estimator model's error.
  for (int p = 0; p < kNumParams; ++p) {
    log.metadata["truth_" + std::string(kParamNames[static_cast<std::size_t>(p)])] =
        FormatDouble(aircraft.params[p]);
  }
  sensors.Reserve(num_steps + 1, &log);

  TruthVector x = trim.state;
  x.segment<3>(kTruthU) = trim.v_air_body + TruthRotationNedBody(x).transpose() * wind_ned;

  double gust_sum = 0.0, gust_max = 0.0;
  double alt_sq = 0.0, alt_max = 0.0, spd_sq = 0.0, spd_max = 0.0;
  std::string failure;
  double failure_t = 0.0;
  std::int64_t k = 0;
  TruthOutputs out;
  TruthSample truth;
  for (;; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Mat3d r_ned_body = TruthRotationNedBody(x);
    const Vec3d euler = EulerFromRotation<double>(r_ned_body);
    const Vec3d omega = TruthRates(x);
    const Vec3d v_ground_body = TruthGroundVelocityBody(x);
    const Vec3d v_ground_ned = r_ned_body * v_ground_body;
    const Vec3d v_air_body = v_ground_body - r_ned_body.transpose() * wind_ned;
    const double airspeed = v_air_body.norm();
    const double altitude = -x(kTruthPd);

    if (!x.allFinite() || !wind_ned.allFinite()) {
      failure = "the state became non-finite";
    } else if (airspeed < kMinAirspeedFraction * sim.airspeed_m_s) {
      std::ostringstream why;
      why << "airspeed fell to " << airspeed << " m/s";
      failure = why.str();
    } else if (altitude <= 0.0) {
      failure = "the aircraft reached the ground";
    }
    if (!failure.empty()) {
      failure_t = t;
      break;
    }

    AutopilotMeasurement meas;
    meas.airspeed_m_s = airspeed;
    meas.altitude_m = altitude;
    meas.climb_rate_m_s = -v_ground_ned(2);
    meas.psi_rad = euler(0);
    meas.theta_rad = euler(1);
    meas.phi_rad = euler(2);
    meas.p_rad_s = omega(0);
    meas.q_rad_s = omega(1);
    meas.r_rad_s = omega(2);
    AutopilotSetpoint sp;
    sp.airspeed_m_s = sim.airspeed_m_s;
    sp.altitude_m = sim.altitude_m;
    double heading_offset = 0.0, heading_rate = 0.0;
    maneuvers.HeadingOffset(t, &heading_offset, &heading_rate);
    sp.heading_rad = sim.heading_rad + heading_offset;  // the autopilot wraps the error
    sp.heading_rate_rad_s = heading_rate;
    const Controls<double> u = autopilot.Update(meas, sp, maneuvers.Excitation(t));

    const TruthVector k1 = dynamics.DerivativeAtDensity(x, u, wind_ned, density.At(x), &out);

    truth.t = t;
    truth.position_ned = TruthPosition(x);
    truth.v_ground_ned = v_ground_ned;
    truth.v_air_body = out.v_air_body;
    truth.omega_body = omega;
    truth.euler = euler;
    truth.specific_force_body = out.specific_force_body;
    truth.wind_ned = wind_ned;
    truth.wind_profile_ned = profile_ned;
    truth.airspeed = out.forces.air.airspeed;
    truth.alpha = out.forces.air.alpha;
    truth.beta = out.forces.air.beta;
    truth.cl = out.forces.coef.CL;
    truth.cd = out.forces.coef.CD;
    truth.controls = u;
    sensors.Sample(k, truth, &log);

    const double gust = (wind_ned - profile_ned).norm();
    gust_sum += gust;
    gust_max = std::max(gust_max, gust);
    const double dh = altitude - sim.altitude_m;
    const double dv = airspeed - sim.airspeed_m_s;
    alt_sq += dh * dh;
    spd_sq += dv * dv;
    alt_max = std::max(alt_max, std::abs(dh));
    spd_max = std::max(spd_max, std::abs(dv));

    if (k == num_steps) break;
    Vec3d wind_next, profile_next;
    wind.Step(k + 1, &wind_next, &profile_next);
    Rk4Step(dynamics, u, wind_ned, wind_next, dt, k1, &density, &x);
    wind_ned = wind_next;
    profile_ned = profile_next;
  }

  if (!failure.empty()) {
    std::ostringstream msg;
    msg << context << ": the simulated flight diverged at t = " << failure_t << " s: " << failure
        << " (check the autopilot gains, turbulence intensity and maneuver amplitudes)";
    throw JobError(msg.str());
  }

  if (summary != nullptr) {
    const double n = static_cast<double>(num_steps + 1);
    summary->duration_s = static_cast<double>(num_steps) * dt;
    summary->num_steps = num_steps;
    summary->dt_s = dt;
    summary->trim = trim;
    summary->mean_gust_m_s = gust_sum / n;
    summary->max_gust_m_s = gust_max;
    summary->rms_altitude_dev_m = std::sqrt(alt_sq / n);
    summary->max_altitude_dev_m = alt_max;
    summary->rms_airspeed_dev_m_s = std::sqrt(spd_sq / n);
    summary->max_airspeed_dev_m_s = spd_max;
  }
}

}  // namespace aerosens
