// Autopilot of the simulated flight (docs/method.md §4): holds airspeed with the throttle, altitude with
// the elevator through a pitch loop, and heading with the aileron through a roll loop, starting
// from the trim. It measures the TRUE state (it is part of the truth simulation, not of the
// estimator).
//
// Loops (errors are command minus measurement; subscript 0 is the trim value):
//   throttle   delta_p = delta_p0 + kp_V e_V + ki_V int(e_V)
//   pitch cmd  theta_c = theta0 + kp_h e_h + ki_h int(e_h) - kd_h hdot        (limited to theta0 +-
//   limit) elevator   delta_e = delta_e0 + s_e (kp_theta (theta_c - theta) - kd_theta q) roll cmd
//   phi_c = phi0 + atan(V psidot_c / g) + kp_psi e_psi + ki_psi int(e_psi)   (|phi_c| <= limit)
//   aileron    delta_a = delta_a0 + s_a (kp_phi (phi_c - phi) - kd_phi p)
// with e_psi wrapped to (-pi, pi], hdot the climb rate (m/s), s_e = sign(Cmde) so that a positive
// pitch demand raises the nose, s_a = sign(Clda). Excitation offsets (maneuvers.h) are added after
// the loops; the result is clamped: throttle to [0, 1], elevons delta_e -+ delta_a to +-elevon_max
// (docs/method.md §2 mixing; the elevator keeps priority). Integrators stop while their output
// saturates.
#pragma once

#include "core/aircraft/aero_model.h"
#include "core/aircraft/aircraft.h"
#include "core/sim/trim.h"

namespace aerosens {

class ConfigNode;

struct AutopilotOptions {
  // Airspeed loop (throttle).
  double airspeed_kp = 0.15;  // throttle per m/s
  double airspeed_ki = 0.05;  // throttle per (m/s s)
  // Altitude loop (pitch command).
  double altitude_kp = 0.04;                  // rad per m
  double altitude_ki = 0.008;                 // rad per (m s)
  double altitude_kd = 0.06;                  // rad per m/s of climb rate
  double pitch_limit_rad = 20.0 * kDegToRad;  // rad, |theta_c - theta0| limit
  // Pitch attitude loop (elevator).
  double pitch_kp = 1.5;   // rad of elevator per rad
  double pitch_kd = 0.12;  // rad of elevator per rad/s of pitch rate
  // Heading loop (roll command).
  double heading_kp = 1.2;                   // rad of roll per rad
  double heading_ki = 0.05;                  // rad of roll per (rad s)
  double roll_limit_rad = 30.0 * kDegToRad;  // rad, |phi_c| limit
  // Roll attitude loop (aileron).
  double roll_kp = 0.6;   // rad of aileron per rad
  double roll_kd = 0.04;  // rad of aileron per rad/s of roll rate
};

// Reads the optional `autopilot:` mapping:
//   airspeed: {kp, ki}  altitude: {kp, ki, kd, pitch_limit_deg}  pitch: {kp, kd}
//   heading: {kp, ki, roll_limit_deg}  roll: {kp, kd}
// Gains must be >= 0, limits in (0, 90) deg.
AutopilotOptions ParseAutopilotOptions(const ConfigNode& node);

struct AutopilotSetpoint {
  double airspeed_m_s = 0.0;
  double altitude_m = 0.0;
  double heading_rad = 0.0;
  double heading_rate_rad_s = 0.0;  // feed-forward for turns and orbits
};

// What the autopilot measures (true values).
struct AutopilotMeasurement {
  double airspeed_m_s = 0.0;
  double altitude_m = 0.0;
  double climb_rate_m_s = 0.0;  // -v_down of the ground velocity
  double psi_rad = 0.0, theta_rad = 0.0, phi_rad = 0.0;
  double p_rad_s = 0.0, q_rad_s = 0.0, r_rad_s = 0.0;
};

// Clamps controls to the aircraft limits: throttle to [0, 1]; delta_e to +-elevon_max, then delta_a
// so that both elevons delta_e -+ delta_a stay within +-elevon_max.
Controls<double> ClampControls(const Aircraft& aircraft, const Controls<double>& u);

class Autopilot {
 public:
  Autopilot(const AutopilotOptions& options, const Aircraft& aircraft, const TrimResult& trim,
            double dt_s, double gravity_m_s2 = kGravity);

  // One update (every simulation step): returns the clamped controls including `excitation`.
  Controls<double> Update(const AutopilotMeasurement& m, const AutopilotSetpoint& sp,
                          const Controls<double>& excitation);

 private:
  AutopilotOptions options_;
  Aircraft aircraft_;
  Controls<double> trim_controls_;
  double trim_theta_rad_;
  double trim_phi_rad_;
  double dt_s_;
  double gravity_m_s2_;
  double elevator_sign_;
  double aileron_sign_;
  double airspeed_integral_ = 0.0;  // m/s s
  double altitude_integral_ = 0.0;  // m s
  double heading_integral_ = 0.0;   // rad s
};

}  // namespace aerosens
