#include "core/sensors/sensors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/config/option_problem.h"
#include "core/math/rotations.h"

namespace aerosens {
namespace {

// Reads an optional angular rate given in deg/s (keys end in _deg_s) into rad/s.
void ReadRateDegS(const ConfigNode& node, const std::string& key, double* out_rad_s) {
  if (!node.Has(key)) return;
  double deg_s = 0.0;
  node.Read(key, &deg_s);
  *out_rad_s = deg_s * kDegToRad;
}

// Reads an optional noise sigma given in degrees (key ends in _deg or _deg_s) into radians.
void ReadNoiseDeg(const ConfigNode& node, const std::string& key, double* out_rad) {
  if (!node.Has(key)) return;
  double deg = 0.0;
  node.Read(key, &deg);
  *out_rad = deg * kDegToRad;
}

void ReadRate(const ConfigNode& node, double* rate_hz) { node.Read("rate_hz", rate_hz); }

void ReadScale(const ConfigNode& node, const std::string& key, double* scale) {
  node.Read(key, scale);
}

InsOptions ParseIns(const ConfigNode& node) {
  InsOptions o;
  ReadRate(node, &o.rate_hz);
  ReadNoiseDeg(node, "gyro_noise_deg_s", &o.gyro_noise_rad_s);
  ReadRateDegS(node, "gyro_bias_p_deg_s", &o.gyro_bias_rad_s(0));
  ReadRateDegS(node, "gyro_bias_q_deg_s", &o.gyro_bias_rad_s(1));
  ReadRateDegS(node, "gyro_bias_r_deg_s", &o.gyro_bias_rad_s(2));
  ReadScale(node, "gyro_scale_factor", &o.gyro_scale_factor);
  ReadNoiseDeg(node, "attitude_noise_deg", &o.attitude_noise_rad);
  node.ReadAngleDeg("attitude_bias_psi_deg", &o.attitude_bias_rad(0));
  node.ReadAngleDeg("attitude_bias_theta_deg", &o.attitude_bias_rad(1));
  node.ReadAngleDeg("attitude_bias_phi_deg", &o.attitude_bias_rad(2));
  ReadScale(node, "attitude_scale_factor", &o.attitude_scale_factor);
  node.Read("accel_noise_m_s2", &o.accel_noise_m_s2);
  node.Read("accel_bias_x_m_s2", &o.accel_bias_m_s2(0));
  node.Read("accel_bias_y_m_s2", &o.accel_bias_m_s2(1));
  node.Read("accel_bias_z_m_s2", &o.accel_bias_m_s2(2));
  ReadScale(node, "accel_scale_factor", &o.accel_scale_factor);
  node.CheckNoUnknownKeys();
  return o;
}

GnssOptions ParseGnss(const ConfigNode& node) {
  GnssOptions o;
  ReadRate(node, &o.rate_hz);
  node.Read("velocity_noise_m_s", &o.velocity_noise_m_s);
  node.Read("velocity_bias_n_m_s", &o.velocity_bias_m_s(0));
  node.Read("velocity_bias_e_m_s", &o.velocity_bias_m_s(1));
  node.Read("velocity_bias_d_m_s", &o.velocity_bias_m_s(2));
  ReadScale(node, "velocity_scale_factor", &o.velocity_scale_factor);
  node.Read("dropout_probability", &o.dropout_probability);
  node.Read("timestamp_jitter_s", &o.timestamp_jitter_s);
  node.CheckNoUnknownKeys();
  return o;
}

AirspeedOptions ParseAirspeed(const ConfigNode& node) {
  AirspeedOptions o;
  ReadRate(node, &o.rate_hz);
  node.Read("noise_m_s", &o.noise_m_s);
  node.Read("bias_m_s", &o.bias_m_s);
  ReadScale(node, "scale_factor", &o.scale_factor);
  node.CheckNoUnknownKeys();
  return o;
}

VaneOptions ParseVanes(const ConfigNode& node) {
  VaneOptions o;
  node.Read("enabled", &o.enabled);
  ReadRate(node, &o.rate_hz);
  ReadNoiseDeg(node, "noise_deg", &o.noise_rad);
  node.ReadAngleDeg("alpha_bias_deg", &o.alpha_bias_rad);
  node.ReadAngleDeg("beta_bias_deg", &o.beta_bias_rad);
  ReadScale(node, "scale_factor", &o.scale_factor);
  node.CheckNoUnknownKeys();
  return o;
}

}  // namespace

std::optional<OptionProblem> SensorOptionsProblem(const SensorOptions& o) {
  const double deg = kRadToDeg;
  for (const auto& [key, v, positive] :
       {std::tuple<const char*, double, bool>{"ins.rate_hz", o.ins.rate_hz, true},
        {"ins.gyro_noise_deg_s", o.ins.gyro_noise_rad_s * deg, false},
        {"ins.gyro_scale_factor", o.ins.gyro_scale_factor, true},
        {"ins.attitude_noise_deg", o.ins.attitude_noise_rad * deg, false},
        {"ins.attitude_scale_factor", o.ins.attitude_scale_factor, true},
        {"ins.accel_noise_m_s2", o.ins.accel_noise_m_s2, false},
        {"ins.accel_scale_factor", o.ins.accel_scale_factor, true},
        {"gnss.rate_hz", o.gnss.rate_hz, true},
        {"gnss.velocity_noise_m_s", o.gnss.velocity_noise_m_s, false},
        {"gnss.velocity_scale_factor", o.gnss.velocity_scale_factor, true},
        {"gnss.timestamp_jitter_s", o.gnss.timestamp_jitter_s, false},
        {"airspeed.rate_hz", o.airspeed.rate_hz, true},
        {"airspeed.noise_m_s", o.airspeed.noise_m_s, false},
        {"airspeed.scale_factor", o.airspeed.scale_factor, true},
        {"vanes.rate_hz", o.vanes.rate_hz, true},
        {"vanes.noise_deg", o.vanes.noise_rad * deg, false},
        {"vanes.scale_factor", o.vanes.scale_factor, true}}) {
    if (auto problem = positive ? PositiveProblem(key, v) : NonNegativeProblem(key, v))
      return problem;
  }
  if (!(o.gnss.dropout_probability >= 0.0 && o.gnss.dropout_probability < 1.0)) {
    return OptionProblem{"gnss.dropout_probability",
                         ValueText(o.gnss.dropout_probability) +
                             " must be in [0, 1) (1 would drop every GNSS sample)"};
  }
  if (o.gnss.timestamp_jitter_s >= 1.0 / o.gnss.rate_hz) {
    return OptionProblem{"gnss.timestamp_jitter_s",
                         ValueText(o.gnss.timestamp_jitter_s) +
                             " s must be smaller than the GNSS period 1 / rate_hz = " +
                             FormatDouble(1.0 / o.gnss.rate_hz) + " s"};
  }
  return std::nullopt;
}

SensorOptions ParseSensorOptions(const ConfigNode& node) {
  SensorOptions o;
  node.CheckFormatVersion(1, "sensors");
  if (auto c = node.OptionalChild("ins")) o.ins = ParseIns(*c);
  if (auto c = node.OptionalChild("gnss")) o.gnss = ParseGnss(*c);
  if (auto c = node.OptionalChild("airspeed")) o.airspeed = ParseAirspeed(*c);
  if (auto c = node.OptionalChild("vanes")) o.vanes = ParseVanes(*c);
  node.CheckNoUnknownKeys();
  if (const std::optional<OptionProblem> problem = SensorOptionsProblem(o))
    node.FailAtPath(problem->key, problem->what);
  return o;
}

void ValidateSensorOptions(const SensorOptions& options, const std::string& context) {
  if (const std::optional<OptionProblem> problem = SensorOptionsProblem(options))
    throw InputError(context + ": " + problem->Describe());
}

SensorOptions LoadSensorOptions(const std::filesystem::path& path) {
  return ParseSensorOptions(ConfigNode::LoadFile(path));
}

std::int64_t SensorDivisor(double rate_hz, double sim_dt_s, const char* key) {
  if (!(sim_dt_s > 0.0) || !std::isfinite(sim_dt_s)) {
    throw InputError("simulation step dt_s = " + FormatDouble(sim_dt_s) + " must be > 0");
  }
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw InputError(std::string("key '") + key + "': rate " + FormatDouble(rate_hz) +
                     " Hz must be > 0");
  }
  const double ratio = 1.0 / (rate_hz * sim_dt_s);  // simulation steps per sample
  const double rounded = std::round(ratio);
  if (rounded < 1.0 || std::abs(ratio - rounded) > 1e-9 * rounded) {
    throw InputError(std::string("key '") + key + "': rate " + FormatDouble(rate_hz) +
                     " Hz is not an integer divisor of the simulation rate " +
                     FormatDouble(1.0 / sim_dt_s) + " Hz (1 / dt_s)");
  }
  return static_cast<std::int64_t>(rounded);
}

SensorSuite::SensorSuite(const SensorOptions& options, std::uint64_t seed, double sim_dt_s)
    : options_(options),
      sim_dt_s_(sim_dt_s),
      ins_divisor_(SensorDivisor(options.ins.rate_hz, sim_dt_s, "sensors.ins.rate_hz")),
      gnss_divisor_(SensorDivisor(options.gnss.rate_hz, sim_dt_s, "sensors.gnss.rate_hz")),
      airspeed_divisor_(
          SensorDivisor(options.airspeed.rate_hz, sim_dt_s, "sensors.airspeed.rate_hz")),
      vane_divisor_(options.vanes.enabled
                        ? SensorDivisor(options.vanes.rate_hz, sim_dt_s, "sensors.vanes.rate_hz")
                        : 1),
      gnss_jitter_steps_(
          static_cast<std::int64_t>(std::round(options.gnss.timestamp_jitter_s / sim_dt_s))),
      ins_rng_(seed, "sensors.ins"),
      gnss_rng_(seed, "sensors.gnss"),
      gnss_dropout_rng_(seed, "sensors.gnss.dropout"),
      gnss_jitter_rng_(seed, "sensors.gnss.jitter"),
      airspeed_rng_(seed, "sensors.airspeed"),
      vane_rng_(seed, "sensors.vanes") {
  // Options changed after parsing (sweep factors on scenario.sensors.*) meet the parser's ranges.
  ValidateSensorOptions(options, "sensors");
  if (gnss_jitter_steps_ < 0 || gnss_jitter_steps_ >= gnss_divisor_) {
    throw InputError("key 'sensors.gnss.timestamp_jitter_s': value " +
                     FormatDouble(options.gnss.timestamp_jitter_s) +
                     " s must be >= 0 and below the GNSS period " +
                     FormatDouble(static_cast<double>(gnss_divisor_) * sim_dt_s) + " s");
  }
  DrawNextGnssStep();
}

void SensorSuite::DrawNextGnssStep() {
  std::int64_t offset = 0;
  if (gnss_jitter_steps_ > 0) {
    const double u = gnss_jitter_rng_.Uniform();
    offset = static_cast<std::int64_t>(u * static_cast<double>(gnss_jitter_steps_ + 1));
    if (offset > gnss_jitter_steps_) offset = gnss_jitter_steps_;
  }
  gnss_next_step_ = gnss_epoch_ * gnss_divisor_ + offset;
}

void SensorSuite::Reserve(std::int64_t num_steps, FlightLog* log) const {
  const auto n = [num_steps](std::int64_t divisor) {
    return static_cast<std::size_t>(num_steps / divisor + 1);
  };
  for (auto* v : log->ins.Columns()) v->reserve(n(ins_divisor_));
  for (auto* v : log->gnss.Columns()) v->reserve(n(gnss_divisor_));
  for (auto* v : log->airspeed.Columns()) v->reserve(n(airspeed_divisor_));
  for (auto* v : log->controls.Columns()) v->reserve(n(ins_divisor_));
  if (options_.vanes.enabled) {
    for (auto* v : log->vanes.Columns()) v->reserve(n(vane_divisor_));
  }
  for (auto* v : log->truth.Columns()) v->reserve(n(ins_divisor_));
}

void SensorSuite::Sample(std::int64_t step, const TruthSample& truth, FlightLog* log) {
  const double t = static_cast<double>(step) * sim_dt_s_;

  if (step % ins_divisor_ == 0) {
    const InsOptions& o = options_.ins;
    InsStream& ins = log->ins;
    ins.t.push_back(t);
    const auto gyro = [&](int i) {
      return o.gyro_scale_factor * truth.omega_body(i) + o.gyro_bias_rad_s(i) +
             o.gyro_noise_rad_s * ins_rng_.Gaussian();
    };
    const auto att = [&](int i) {
      return o.attitude_scale_factor * truth.euler(i) + o.attitude_bias_rad(i) +
             o.attitude_noise_rad * ins_rng_.Gaussian();
    };
    const auto acc = [&](int i) {
      return o.accel_scale_factor * truth.specific_force_body(i) + o.accel_bias_m_s2(i) +
             o.accel_noise_m_s2 * ins_rng_.Gaussian();
    };
    // Draw order is fixed: p, q, r, psi, theta, phi, a_x, a_y, a_z.
    ins.p.push_back(gyro(0));
    ins.q.push_back(gyro(1));
    ins.r.push_back(gyro(2));
    ins.psi.push_back(WrapPi(att(0)));
    ins.theta.push_back(att(1));
    ins.phi.push_back(att(2));
    ins.ax.push_back(acc(0));
    ins.ay.push_back(acc(1));
    ins.az.push_back(acc(2));

    ControlStream& c = log->controls;
    c.t.push_back(t);
    c.delta_a.push_back(truth.controls.delta_a);
    c.delta_e.push_back(truth.controls.delta_e);
    c.delta_p.push_back(truth.controls.delta_p);

    TruthStream& tr = log->truth;
    tr.t.push_back(t);
    tr.pn.push_back(truth.position_ned(0));
    tr.pe.push_back(truth.position_ned(1));
    tr.pd.push_back(truth.position_ned(2));
    tr.vn.push_back(truth.v_ground_ned(0));
    tr.ve.push_back(truth.v_ground_ned(1));
    tr.vd.push_back(truth.v_ground_ned(2));
    tr.u.push_back(truth.v_air_body(0));
    tr.v.push_back(truth.v_air_body(1));
    tr.w.push_back(truth.v_air_body(2));
    tr.p.push_back(truth.omega_body(0));
    tr.q.push_back(truth.omega_body(1));
    tr.r.push_back(truth.omega_body(2));
    tr.psi.push_back(truth.euler(0));
    tr.theta.push_back(truth.euler(1));
    tr.phi.push_back(truth.euler(2));
    tr.ax.push_back(truth.specific_force_body(0));
    tr.ay.push_back(truth.specific_force_body(1));
    tr.az.push_back(truth.specific_force_body(2));
    tr.wn.push_back(truth.wind_ned(0));
    tr.we.push_back(truth.wind_ned(1));
    tr.wd.push_back(truth.wind_ned(2));
    tr.wn_profile.push_back(truth.wind_profile_ned(0));
    tr.we_profile.push_back(truth.wind_profile_ned(1));
    tr.wd_profile.push_back(truth.wind_profile_ned(2));
    tr.airspeed.push_back(truth.airspeed);
    tr.alpha.push_back(truth.alpha);
    tr.beta.push_back(truth.beta);
    tr.cl.push_back(truth.cl);
    tr.cd.push_back(truth.cd);
  }

  if (step >= gnss_next_step_) {
    const GnssOptions& o = options_.gnss;
    Vec3d v;
    for (int i = 0; i < 3; ++i) {
      v(i) = o.velocity_scale_factor * truth.v_ground_ned(i) + o.velocity_bias_m_s(i) +
             o.velocity_noise_m_s * gnss_rng_.Gaussian();
    }
    const bool dropped =
        o.dropout_probability > 0.0 && gnss_dropout_rng_.Uniform() < o.dropout_probability;
    if (!dropped) {
      GnssStream& g = log->gnss;
      g.t.push_back(t);
      g.vn.push_back(v(0));
      g.ve.push_back(v(1));
      g.vd.push_back(v(2));
    }
    gnss_epoch_ = step / gnss_divisor_ + 1;
    DrawNextGnssStep();
  }

  if (step % airspeed_divisor_ == 0) {
    const AirspeedOptions& o = options_.airspeed;
    log->airspeed.t.push_back(t);
    log->airspeed.v.push_back(o.scale_factor * truth.airspeed + o.bias_m_s +
                              o.noise_m_s * airspeed_rng_.Gaussian());
  }

  if (options_.vanes.enabled && step % vane_divisor_ == 0) {
    const VaneOptions& o = options_.vanes;
    VaneStream& vs = log->vanes;
    vs.t.push_back(t);
    vs.alpha.push_back(o.scale_factor * truth.alpha + o.alpha_bias_rad +
                       o.noise_rad * vane_rng_.Gaussian());
    vs.beta.push_back(o.scale_factor * truth.beta + o.beta_bias_rad +
                      o.noise_rad * vane_rng_.Gaussian());
  }

  const auto next_multiple = [step](std::int64_t divisor) {
    return (step / divisor + 1) * divisor;
  };
  next_due_step_ =
      std::min({next_multiple(ins_divisor_), next_multiple(airspeed_divisor_), gnss_next_step_,
                options_.vanes.enabled ? next_multiple(vane_divisor_)
                                       : std::numeric_limits<std::int64_t>::max()});
}

}  // namespace aerosens
