#include "core/sim/autopilot.h"

#include <algorithm>
#include <cmath>

#include "core/config/config_node.h"
#include "core/math/rotations.h"

namespace aerosens {
namespace {

constexpr double kMaxGain = 1e6;
constexpr double kHeadingIntegralBand = 10.0 * kDegToRad;  // rad

void ReadGain(const ConfigNode& node, const std::string& key, double* out) {
  node.ReadInRange(key, out, 0.0, kMaxGain);
}

void ReadLimitDeg(const ConfigNode& node, const std::string& key, double* out_rad) {
  node.ReadAngleDeg(key, out_rad);
  if (!(*out_rad > 0.0) || !(*out_rad < 0.5 * kPi)) node.Fail(key, "must be in (0, 90) deg");
}

}  // namespace

AutopilotOptions ParseAutopilotOptions(const ConfigNode& node) {
  AutopilotOptions o;
  if (auto n = node.OptionalChild("airspeed")) {
    ReadGain(*n, "kp", &o.airspeed_kp);
    ReadGain(*n, "ki", &o.airspeed_ki);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("altitude")) {
    ReadGain(*n, "kp", &o.altitude_kp);
    ReadGain(*n, "ki", &o.altitude_ki);
    ReadGain(*n, "kd", &o.altitude_kd);
    ReadLimitDeg(*n, "pitch_limit_deg", &o.pitch_limit_rad);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("pitch")) {
    ReadGain(*n, "kp", &o.pitch_kp);
    ReadGain(*n, "kd", &o.pitch_kd);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("heading")) {
    ReadGain(*n, "kp", &o.heading_kp);
    ReadGain(*n, "ki", &o.heading_ki);
    ReadLimitDeg(*n, "roll_limit_deg", &o.roll_limit_rad);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("roll")) {
    ReadGain(*n, "kp", &o.roll_kp);
    ReadGain(*n, "kd", &o.roll_kd);
    n->CheckNoUnknownKeys();
  }
  node.CheckNoUnknownKeys();
  return o;
}

Controls<double> ClampControls(const Aircraft& aircraft, const Controls<double>& u) {
  Controls<double> c;
  const double lim = aircraft.elevon_max_rad;
  c.delta_p = std::clamp(u.delta_p, 0.0, 1.0);
  c.delta_e = std::clamp(u.delta_e, -lim, lim);
  const double a_lim = lim - std::abs(c.delta_e);
  c.delta_a = std::clamp(u.delta_a, -a_lim, a_lim);
  return c;
}

Autopilot::Autopilot(const AutopilotOptions& options, const Aircraft& aircraft,
                     const TrimResult& trim, double dt_s, double gravity_m_s2)
    : options_(options),
      aircraft_(aircraft),
      trim_controls_(trim.controls),
      trim_theta_rad_(trim.theta_rad),
      trim_phi_rad_(trim.phi_rad),
      dt_s_(dt_s),
      gravity_m_s2_(gravity_m_s2),
      elevator_sign_(aircraft.params[kCmde] < 0.0 ? -1.0 : 1.0),
      aileron_sign_(aircraft.params[kClda] < 0.0 ? -1.0 : 1.0) {}

Controls<double> Autopilot::Update(const AutopilotMeasurement& m, const AutopilotSetpoint& sp,
                                   const Controls<double>& excitation) {
  const AutopilotOptions& o = options_;

  // Airspeed -> throttle.
  const double e_v = sp.airspeed_m_s - m.airspeed_m_s;
  const double dp_raw =
      trim_controls_.delta_p + o.airspeed_kp * e_v + o.airspeed_ki * airspeed_integral_;

  // Altitude -> pitch command -> elevator.
  const double e_h = sp.altitude_m - m.altitude_m;
  const double theta_dev_raw =
      o.altitude_kp * e_h + o.altitude_ki * altitude_integral_ - o.altitude_kd * m.climb_rate_m_s;
  const double theta_dev = std::clamp(theta_dev_raw, -o.pitch_limit_rad, o.pitch_limit_rad);
  const double theta_c = trim_theta_rad_ + theta_dev;
  const double nose_up = o.pitch_kp * (theta_c - m.theta_rad) - o.pitch_kd * m.q_rad_s;
  const double de_raw = trim_controls_.delta_e + elevator_sign_ * nose_up;

  // Heading -> roll command -> aileron.
  // WrapPi returns its argument unchanged on (-pi, pi]: skip its remainder call there.
  const double e_psi_raw = sp.heading_rad - m.psi_rad;
  const double e_psi = e_psi_raw > -kPi && e_psi_raw <= kPi ? e_psi_raw : WrapPi(e_psi_raw);
  const double phi_ff = sp.heading_rate_rad_s == 0.0
                            ? 0.0
                            : std::atan(m.airspeed_m_s * sp.heading_rate_rad_s / gravity_m_s2_);
  const double phi_c_raw =
      trim_phi_rad_ + phi_ff + o.heading_kp * e_psi + o.heading_ki * heading_integral_;
  const double phi_c = std::clamp(phi_c_raw, -o.roll_limit_rad, o.roll_limit_rad);
  const double roll_right = o.roll_kp * (phi_c - m.phi_rad) - o.roll_kd * m.p_rad_s;
  const double da_raw = trim_controls_.delta_a + aileron_sign_ * roll_right;

  Controls<double> u;
  u.delta_a = da_raw + excitation.delta_a;
  u.delta_e = de_raw + excitation.delta_e;
  u.delta_p = dp_raw + excitation.delta_p;
  const Controls<double> out = ClampControls(aircraft_, u);

  // Integrators, frozen while their loop's output saturates in the direction the error pushes.
  const bool throttle_sat =
      (out.delta_p != u.delta_p) && ((u.delta_p > out.delta_p) == (e_v > 0.0));
  if (!throttle_sat) airspeed_integral_ += e_v * dt_s_;
  const bool elevator_sat = out.delta_e != u.delta_e;
  if (theta_dev == theta_dev_raw && !elevator_sat) altitude_integral_ += e_h * dt_s_;
  // The heading integrator only trims out small steady errors, not turns.
  if (phi_c == phi_c_raw && std::abs(e_psi) < kHeadingIntegralBand)
    heading_integral_ += e_psi * dt_s_;
  return out;
}

}  // namespace aerosens
