// Sensor models of the simulated low-cost avionics (docs/method.md §3): INS (gyro rates, attitude,
// accelerometer specific force), GNSS ground velocity, scalar airspeed and optional alpha/beta
// vanes.
//
// Every measured quantity follows y = scale_factor * x + bias + sigma * n, n ~ N(0, 1) white, with
// constant bias and scale factor per quantity (defaults 0 and 1). The yaw measurement is wrapped to
// (-pi, pi]. Each stream runs at its own rate, which must be an integer divisor of the simulation
// rate; a stream's samples are taken at the simulation steps k with k % (sim_rate / rate) == 0 and
// stamped t = k * sim_dt_s. GNSS can drop samples (independent Bernoulli per epoch) and can have
// timestamp jitter: epoch n is taken at step n * divisor + j_n with j_n uniform on {0, ..., J},
// J = round(timestamp_jitter_s / sim_dt_s) < divisor, so samples stay ordered and the value matches
// its timestamp.
//
// Randomness: one Rng per sensor seeded from (seed, "sensors.<name>") and separate streams for GNSS
// dropout and jitter; noise is drawn for every epoch, dropped or not, so changing the dropout
// probability does not change the noise of the samples that remain (common random numbers).
//
// Units inside: radians, m/s, m/s^2. Config keys (configs/sensors/*.yaml, docs/file-formats.md):
// degrees only in keys ending in _deg (angles) and _deg_s (angular rates).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "core/aircraft/aero_model.h"
#include "core/config/option_problem.h"
#include "core/flight_log/flight_log.h"
#include "core/math/random.h"
#include "core/math/types.h"

namespace aerosens {

class ConfigNode;

struct InsOptions {
  double rate_hz = 100.0;                       // Hz
  double gyro_noise_rad_s = 0.5 * kDegToRad;    // rad/s, 1-sigma, each of p, q, r
  Vec3d gyro_bias_rad_s = Vec3d::Zero();        // rad/s, [p, q, r]
  double gyro_scale_factor = 1.0;               // -
  double attitude_noise_rad = 1.0 * kDegToRad;  // rad, 1-sigma, each of psi, theta, phi
  Vec3d attitude_bias_rad = Vec3d::Zero();      // rad, [psi, theta, phi]
  double attitude_scale_factor = 1.0;           // -
  double accel_noise_m_s2 = 0.1;                // m/s^2, 1-sigma, each of a_x, a_y, a_z
  Vec3d accel_bias_m_s2 = Vec3d::Zero();        // m/s^2, [a_x, a_y, a_z]
  double accel_scale_factor = 1.0;              // -
};

struct GnssOptions {
  double rate_hz = 10.0;                    // Hz
  double velocity_noise_m_s = 0.3;          // m/s, 1-sigma, each of v_n, v_e, v_d
  Vec3d velocity_bias_m_s = Vec3d::Zero();  // m/s, [v_n, v_e, v_d]
  double velocity_scale_factor = 1.0;       // -
  double dropout_probability = 0.0;         // -, probability that an epoch is lost, in [0, 1)
  double timestamp_jitter_s = 0.0;          // s, maximum delay of an epoch (0 = regular)
};

struct AirspeedOptions {
  double rate_hz = 100.0;     // Hz
  double noise_m_s = 1.0;     // m/s, 1-sigma
  double bias_m_s = 0.0;      // m/s
  double scale_factor = 1.0;  // -
};

struct VaneOptions {
  bool enabled = false;                // logged only when true (baseline only; docs/method.md §3)
  double rate_hz = 100.0;              // Hz
  double noise_rad = 1.0 * kDegToRad;  // rad, 1-sigma, each of alpha, beta
  double alpha_bias_rad = 0.0;         // rad
  double beta_bias_rad = 0.0;          // rad
  double scale_factor = 1.0;           // -
};

struct SensorOptions {
  InsOptions ins;
  GnssOptions gnss;
  AirspeedOptions airspeed;
  VaneOptions vanes;
};

// Reads the schema of configs/sensors/*.yaml from a mapping (a file's root or an inline `sensors:`
// block). Every key is optional with the docs/method.md §3 default; unknown keys, wrong types and
// out-of-range values are InputErrors naming file:line and key path.
// Every range of the sensor options, named by its key in the sensors file ("gnss.rate_hz"): the
// first value outside its range, if any. ParseSensorOptions reports it at the key's line;
// ValidateSensorOptions throws an InputError "<context>: <key>: <what>" for options set in code.
std::optional<OptionProblem> SensorOptionsProblem(const SensorOptions& options);
void ValidateSensorOptions(const SensorOptions& options, const std::string& context);

SensorOptions ParseSensorOptions(const ConfigNode& node);
SensorOptions LoadSensorOptions(const std::filesystem::path& path);

// Samples per simulation step of a stream at `rate_hz` (sim_rate / rate); InputError naming `key`
// ("sensors.gnss.rate_hz") when the rate is not an integer divisor of 1 / sim_dt_s.
std::int64_t SensorDivisor(double rate_hz, double sim_dt_s, const char* key);

// The true state at one simulation step, in the frames and units of docs/method.md §1.
struct TruthSample {
  double t = 0.0;                             // s (the suite stamps samples with step * sim_dt_s)
  Vec3d position_ned = Vec3d::Zero();         // m
  Vec3d v_ground_ned = Vec3d::Zero();         // m/s
  Vec3d v_air_body = Vec3d::Zero();           // m/s, [u, v, w]
  Vec3d omega_body = Vec3d::Zero();           // rad/s, [p, q, r]
  Vec3d euler = Vec3d::Zero();                // rad, [psi, theta, phi]
  Vec3d specific_force_body = Vec3d::Zero();  // m/s^2, non-gravitational acceleration, body axes
  Vec3d wind_ned = Vec3d::Zero();             // m/s, total wind
  Vec3d wind_profile_ned = Vec3d::Zero();     // m/s, deterministic profile alone
  double airspeed = 0.0;                      // m/s
  double alpha = 0.0;                         // rad
  double beta = 0.0;                          // rad
  double cl = 0.0;                            // -, truth-model lift coefficient
  double cd = 0.0;                            // -, truth-model drag coefficient
  Controls<double> controls;                  // rad, rad, 0..1
};

class SensorSuite {
 public:
  // Validates the rates against sim_dt_s (InputError naming the key) and seeds the random streams.
  SensorSuite(const SensorOptions& options, std::uint64_t seed, double sim_dt_s);

  // Called by the simulator at every integration step index k (t = k * sim_dt), k = 0, 1, 2, ... in
  // order. Appends to each stream of `log` whose sample is due at this step, plus truth and
  // controls (noise-free) at the INS rate.
  void Sample(std::int64_t step, const TruthSample& truth, FlightLog* log);
  // Whether Sample would append anything at `step` (the steps after the last Sample call), so that
  // the simulator builds a TruthSample only when a stream is due.
  bool Due(std::int64_t step) const { return step >= next_due_step_; }

  // Reserves room in every stream of `log` for a run of `num_steps` simulation steps.
  void Reserve(std::int64_t num_steps, FlightLog* log) const;

  std::int64_t ins_divisor() const { return ins_divisor_; }
  std::int64_t gnss_divisor() const { return gnss_divisor_; }
  std::int64_t airspeed_divisor() const { return airspeed_divisor_; }
  std::int64_t vane_divisor() const { return vane_divisor_; }

 private:
  void DrawNextGnssStep();

  SensorOptions options_;
  double sim_dt_s_;
  std::int64_t ins_divisor_;
  std::int64_t gnss_divisor_;
  std::int64_t airspeed_divisor_;
  std::int64_t vane_divisor_;
  std::int64_t gnss_jitter_steps_;
  Rng ins_rng_;
  Rng gnss_rng_;
  Rng gnss_dropout_rng_;
  Rng gnss_jitter_rng_;
  Rng airspeed_rng_;
  Rng vane_rng_;
  std::int64_t gnss_epoch_ = 0;      // index of the next GNSS epoch
  std::int64_t gnss_next_step_ = 0;  // step at which that epoch is sampled
  std::int64_t next_due_step_ = 0;   // first step after the last Sample at which a stream is due
};

}  // namespace aerosens
