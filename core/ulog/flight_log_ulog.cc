#include "core/ulog/flight_log_ulog.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "core/aircraft/aero_model.h"
#include "core/atmosphere/isa.h"
#include "core/common/error.h"
#include "core/math/rotations.h"
#include "core/ulog/px4_messages.h"

namespace aerosens {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEarthRadiusM = 6378137.0;         // WGS-84 equatorial radius (flat-earth offsets)
constexpr std::uint64_t kSlowIntervalUs = 100'000;  // 10 Hz topics
constexpr std::uint64_t kStatusIntervalUs = 1'000'000;  // 1 Hz topics
constexpr std::uint64_t kStartOffsetUs = 500'000;       // t = 0 after the logging start

// Linear interpolation of y(t) at tq (clamped at the ends); NaN without samples.
class Interp {
 public:
  Interp(const std::vector<double>& t, const std::vector<double>& y) : t_(t), y_(y) {}
  double At(double tq) {
    if (t_.empty()) return kNaN;
    if (tq <= t_.front()) return y_.front();
    if (tq >= t_.back()) return y_.back();
    while (k_ + 1 < t_.size() && t_[k_ + 1] <= tq) ++k_;
    while (k_ > 0 && t_[k_] > tq) --k_;
    const double a = (tq - t_[k_]) / (t_[k_ + 1] - t_[k_]);
    return (1.0 - a) * y_[k_] + a * y_[k_ + 1];
  }

 private:
  const std::vector<double>& t_;
  const std::vector<double>& y_;
  std::size_t k_ = 0;
};

// Central difference of y at sample i (one-sided at the ends); 0 for a single sample.
double Derivative(const std::vector<double>& t, const std::vector<double>& y, std::size_t i) {
  if (t.size() < 2) return 0.0;
  const std::size_t a = i == 0 ? 0 : i - 1;
  const std::size_t b = i + 1 == t.size() ? i : i + 1;
  return (y[b] - y[a]) / (t[b] - t[a]);
}

class Builder {
 public:
  Builder(const FlightLog& log, const FlightLogUlogOptions& o) : log_(log), o_(o) {}

  UlogFileWriter Build();

 private:
  struct Pending {
    std::uint64_t t_us;
    std::size_t order;
    std::uint16_t msg_id;
    UlogRecord record;
  };
  bool Wanted(std::string_view topic) const { return !o_.omit_topics.contains(topic); }
  std::uint64_t Us(double t_s) const {
    return o_.logging_start_us + kStartOffsetUs +
           static_cast<std::uint64_t>(std::llround(std::max(t_s, 0.0) * 1e6));
  }
  UlogRecord Record(std::string_view topic, std::uint64_t t_us) {
    UlogRecord r(formats_.at(std::string(topic)));
    r.SetU64("timestamp", t_us);
    return r;
  }
  void Push(std::string_view topic, std::uint64_t t_us, const UlogRecord& r) {
    pending_.push_back({t_us, pending_.size(), ids_.at(std::string(topic)), r});
  }
  // timestamp_sample = timestamp: the simulated sensors have no latency.
  static void SetSample(UlogRecord* r, std::uint64_t t_us) { r->SetU64("timestamp_sample", t_us); }
  // Truth altitude (m AMSL) at t; the log's altitude metadata without truth.
  double Altitude(double t) {
    if (log_.has_truth()) return -truth_pd_.At(t);
    const auto it = log_.metadata.find("altitude_m");
    return it != log_.metadata.end() ? std::stod(it->second) : 0.0;
  }
  double Density(double altitude_m) const {
    const auto it = log_.metadata.find("density_kg_m3");
    return it != log_.metadata.end() ? std::stod(it->second) : IsaDensity(altitude_m);
  }

  void Ins();
  void Gnss();
  void LocalPosition();
  void Airspeed();
  void AirData();
  void Controls();
  void Status();
  void Truth();
  void Vanes();

  const FlightLog& log_;
  const FlightLogUlogOptions& o_;
  std::map<std::string, UlogWriterFormat> formats_;
  std::map<std::string, std::uint16_t> ids_;
  std::vector<Pending> pending_;
  Interp truth_pd_{log_.truth.t, log_.truth.pd};
};

void Builder::Ins() {
  const InsStream& s = log_.ins;
  const double dt_us = s.size() > 1 ? (s.t.back() - s.t.front()) / (s.size() - 1) * 1e6 : 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t t = Us(s.t[i]);
    if (Wanted("sensor_combined")) {
      UlogRecord r = Record("sensor_combined", t);
      r.Set("gyro_rad", s.p[i], 0).Set("gyro_rad", s.q[i], 1).Set("gyro_rad", s.r[i], 2);
      r.Set("accelerometer_m_s2", s.ax[i], 0)
          .Set("accelerometer_m_s2", s.ay[i], 1)
          .Set("accelerometer_m_s2", s.az[i], 2);
      r.Set("gyro_integral_dt", dt_us).Set("accelerometer_integral_dt", dt_us);
      Push("sensor_combined", t, r);
    }
    if (Wanted("vehicle_angular_velocity")) {
      UlogRecord r = Record("vehicle_angular_velocity", t);
      SetSample(&r, t);
      r.Set("xyz", s.p[i], 0).Set("xyz", s.q[i], 1).Set("xyz", s.r[i], 2);
      r.Set("xyz_derivative", Derivative(s.t, s.p, i), 0)
          .Set("xyz_derivative", Derivative(s.t, s.q, i), 1)
          .Set("xyz_derivative", Derivative(s.t, s.r, i), 2);
      Push("vehicle_angular_velocity", t, r);
    }
    if (Wanted("vehicle_attitude")) {
      UlogRecord r = Record("vehicle_attitude", t);
      SetSample(&r, t);
      Quatd q = QuaternionFromEuler(s.psi[i], s.theta[i], s.phi[i]);
      if (q.w() < 0.0) q.coeffs() = -q.coeffs();
      r.Set("q", q.w(), 0).Set("q", q.x(), 1).Set("q", q.y(), 2).Set("q", q.z(), 3);
      Push("vehicle_attitude", t, r);
    }
  }
}

void Builder::Gnss() {
  const GnssStream& s = log_.gnss;
  Interp pn(log_.truth.t, log_.truth.pn), pe(log_.truth.t, log_.truth.pe);
  const double lat0 = o_.home_lat_deg * std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t t = Us(s.t[i]);
    const double north = log_.has_truth() ? pn.At(s.t[i]) : 0.0;
    const double east = log_.has_truth() ? pe.At(s.t[i]) : 0.0;
    const double lat = o_.home_lat_deg + north / kEarthRadiusM * 180.0 / std::numbers::pi;
    const double lon =
        o_.home_lon_deg + east / (kEarthRadiusM * std::cos(lat0)) * 180.0 / std::numbers::pi;
    for (const char* topic : {"sensor_gps", "vehicle_gps_position"}) {
      if (!Wanted(topic)) continue;
      UlogRecord r = Record(topic, t);
      SetSample(&r, t);
      r.Set("device_id", 11010053);  // a plausible UART GNSS device id (any value does)
      r.Set("lat", lat * 1e7).Set("lon", lon * 1e7).Set("alt", Altitude(s.t[i]) * 1e3);
      r.Set("alt_ellipsoid", Altitude(s.t[i]) * 1e3);
      r.Set("s_variance_m_s", 0.3).Set("c_variance_rad", 0.02).Set("fix_type", 3);
      r.Set("eph", 1.0).Set("epv", 1.5).Set("hdop", 0.8).Set("vdop", 1.1);
      r.Set("jamming_state", 1).Set("spoofing_state", 1);
      r.Set("vel_m_s", std::hypot(s.vn[i], s.ve[i]));
      r.Set("vel_n_m_s", s.vn[i]).Set("vel_e_m_s", s.ve[i]).Set("vel_d_m_s", s.vd[i]);
      r.Set("cog_rad", std::atan2(s.ve[i], s.vn[i])).Set("vel_ned_valid", 1);
      r.Set("satellites_used", 14).Set("heading", kNaN).Set("heading_offset", kNaN);
      r.Set("heading_accuracy", kNaN);
      Push(topic, t, r);
    }
  }
}

void Builder::LocalPosition() {
  const TruthStream& s = log_.truth;
  if (!Wanted("vehicle_local_position") || !log_.has_truth()) return;
  std::uint64_t next = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t t = Us(s.t[i]);
    if (t < next) continue;
    next = t + kSlowIntervalUs;
    UlogRecord r = Record("vehicle_local_position", t);
    SetSample(&r, t);
    for (const char* flag : {"xy_valid", "z_valid", "v_xy_valid", "v_z_valid",
                             "heading_good_for_control", "xy_global", "z_global"})
      r.Set(flag, 1);
    r.Set("x", s.pn[i]).Set("y", s.pe[i]).Set("z", s.pd[i]);
    r.Set("vx", s.vn[i]).Set("vy", s.ve[i]).Set("vz", s.vd[i]).Set("z_deriv", s.vd[i]);
    r.Set("ax", Derivative(s.t, s.vn, i))
        .Set("ay", Derivative(s.t, s.ve, i))
        .Set("az", Derivative(s.t, s.vd, i));
    r.Set("heading", s.psi[i]);
    r.SetU64("ref_timestamp", o_.logging_start_us);
    r.Set("ref_lat", o_.home_lat_deg).Set("ref_lon", o_.home_lon_deg).Set("ref_alt", 0.0);
    r.Set("dist_bottom", -s.pd[i]);
    r.Set("eph", 1.0).Set("epv", 1.5).Set("evh", 0.3).Set("evv", 0.3);
    Push("vehicle_local_position", t, r);
  }
}

void Builder::Airspeed() {
  const AirspeedStream& s = log_.airspeed;
  std::uint64_t next = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t t = Us(s.t[i]);
    const double h = Altitude(s.t[i]);
    const double ias = s.v[i] * std::sqrt(Density(h) / kIsaRho0);
    if (Wanted("airspeed")) {
      UlogRecord r = Record("airspeed", t);
      SetSample(&r, t);
      r.Set("indicated_airspeed_m_s", ias).Set("true_airspeed_m_s", s.v[i]);
      r.Set("air_temperature_celsius", IsaTemperature(h) - 273.15).Set("confidence", 1.0);
      Push("airspeed", t, r);
    }
    if (Wanted("airspeed_validated") && t >= next) {
      next = t + kSlowIntervalUs;
      UlogRecord r = Record("airspeed_validated", t);
      r.Set("indicated_airspeed_m_s", ias).Set("calibrated_airspeed_m_s", ias);
      r.Set("true_airspeed_m_s", s.v[i]);
      r.Set("calibrated_ground_minus_wind_m_s", kNaN).Set("true_ground_minus_wind_m_s", kNaN);
      r.Set("airspeed_sensor_measurement_valid", 1).Set("selected_airspeed_index", 1);
      Push("airspeed_validated", t, r);
    }
  }
}

void Builder::AirData() {
  if (!Wanted("vehicle_air_data")) return;
  const std::vector<double>& ts = log_.has_truth() ? log_.truth.t : log_.ins.t;
  std::uint64_t next = 0;
  for (double ti : ts) {
    const std::uint64_t t = Us(ti);
    if (t < next) continue;
    next = t + kSlowIntervalUs;
    const double h = Altitude(ti);
    UlogRecord r = Record("vehicle_air_data", t);
    SetSample(&r, t);
    r.Set("baro_device_id", 6620172);  // a plausible I2C barometer device id (any value does)
    r.Set("baro_alt_meter", h).Set("baro_temp_celcius", IsaTemperature(h) - 273.15);
    r.Set("baro_pressure_pa", IsaPressure(h)).Set("rho", Density(h));
    Push("vehicle_air_data", t, r);
  }
}

void Builder::Controls() {
  const ControlStream& s = log_.controls;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t t = Us(s.t[i]);
    if (Wanted("actuator_servos")) {
      // delta_L, delta_R of the aero model (docs/method.md §2) are, physically, the right and the
      // left elevon (docs/ulog.md, "Control surfaces"); PX4 counts trailing edge up positive.
      double delta_l = 0.0, delta_r = 0.0;
      AileronElevatorToElevons(s.delta_a[i], s.delta_e[i], &delta_l, &delta_r);
      UlogRecord r = Record("actuator_servos", t);
      SetSample(&r, t);
      r.Set("control", -delta_r / o_.elevon_max_rad, 0);              // CA_SV_CS0: left elevon
      r.Set("control", -delta_l / o_.elevon_max_rad, 1);              // CA_SV_CS1: right elevon
      for (std::size_t k = 2; k < 8; ++k) r.Set("control", kNaN, k);  // unused: NaN (disarmed)
      Push("actuator_servos", t, r);
    }
    if (Wanted("actuator_motors")) {
      UlogRecord r = Record("actuator_motors", t);
      SetSample(&r, t);
      r.Set("control", s.delta_p[i], 0);
      for (std::size_t k = 1; k < 12; ++k) r.Set("control", kNaN, k);
      Push("actuator_motors", t, r);
    }
  }
}

void Builder::Status() {
  const double t_end = log_.ins.t.back();
  for (double ti = 0.0; ti <= t_end + 1e-9; ti += 1.0) {
    const std::uint64_t t = Us(ti);
    if (Wanted("vehicle_status")) {
      UlogRecord r = Record("vehicle_status", t);
      r.SetU64("armed_time", o_.logging_start_us).SetU64("takeoff_time", o_.logging_start_us);
      r.Set("arming_state", 2);  // ARMING_STATE_ARMED
      r.SetU64("nav_state_timestamp", o_.logging_start_us);
      r.Set("nav_state_user_intention", 2).Set("nav_state", 2);  // NAVIGATION_STATE_POSCTL
      r.Set("vehicle_type", 2);                                  // VEHICLE_TYPE_FIXED_WING
      r.Set("system_type", 1);                                   // MAV_TYPE_FIXED_WING (MAVLink)
      r.Set("system_id", 1).Set("component_id", 1);
      r.Set("safety_off", 1).Set("power_input_valid", 1).Set("pre_flight_checks_pass", 1);
      Push("vehicle_status", t, r);
    }
    if (Wanted("vehicle_land_detected") && !log_.has_flight_state()) {
      UlogRecord r = Record("vehicle_land_detected", t);  // in the air: every flag false
      r.Set("horizontal_movement", 1).Set("rotational_movement", 1);
      Push("vehicle_land_detected", t, r);
    }
  }
  // A log with a flight state (a landing): the land detector publishes on each change, as PX4's.
  if (Wanted("vehicle_land_detected") && log_.has_flight_state()) {
    for (std::size_t i = 0; i < log_.flight_state.size(); ++i) {
      const bool landed = log_.flight_state.landed[i] >= 0.5;
      const std::uint64_t t = Us(log_.flight_state.t[i]);
      UlogRecord r = Record("vehicle_land_detected", t);
      r.Set("landed", landed ? 1 : 0).Set("ground_contact", landed ? 1 : 0);
      r.Set("horizontal_movement", landed ? 0 : 1).Set("rotational_movement", landed ? 0 : 1);
      Push("vehicle_land_detected", t, r);
    }
  }
}

void Builder::Truth() {
  TruthStream truth = log_.truth;
  const auto cols = truth.Columns();
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::uint64_t t = Us(truth.t[i]);
    UlogRecord r = Record(kUlogTruthTopic, t);
    for (std::size_t c = 0; c < kUlogTruthFields.size(); ++c)
      r.Set(kUlogTruthFields[c], (*cols[c + 1])[i]);
    Push(kUlogTruthTopic, t, r);
  }
}

void Builder::Vanes() {
  const VaneStream& s = log_.vanes;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t t = Us(s.t[i]);
    UlogRecord r = Record(kUlogVanesTopic, t);
    r.Set("alpha_rad", s.alpha[i]).Set("beta_rad", s.beta[i]);
    Push(kUlogVanesTopic, t, r);
  }
}

UlogFileWriter Builder::Build() {
  if (log_.ins.size() == 0) throw InputError("ULog writer: the flight log has no INS samples");
  std::vector<std::string> topics;
  for (std::string_view name : Px4TopicNames()) {
    if (!Wanted(name)) continue;
    if (name == "vehicle_local_position" && !log_.has_truth()) continue;
    formats_.emplace(std::string(name), Px4TopicFormat(name));
    topics.emplace_back(name);
  }
  const bool truth = o_.write_truth && log_.has_truth() && Wanted(kUlogTruthTopic);
  const bool vanes = o_.write_vanes && log_.has_vanes() && Wanted(kUlogVanesTopic);
  if (truth) {
    std::vector<UlogWriterField> fields{{"uint64_t", "timestamp", 0}};
    for (std::string_view f : kUlogTruthFields) fields.push_back({"double", std::string(f), 0});
    formats_.emplace(std::string(kUlogTruthTopic),
                     MakeUlogWriterFormat(std::string(kUlogTruthTopic), fields));
    topics.emplace_back(kUlogTruthTopic);
  }
  if (vanes) {
    formats_.emplace(
        std::string(kUlogVanesTopic),
        MakeUlogWriterFormat(
            std::string(kUlogVanesTopic),
            {{"uint64_t", "timestamp", 0}, {"float", "alpha_rad", 0}, {"float", "beta_rad", 0}}));
    topics.emplace_back(kUlogVanesTopic);
  }

  UlogFileWriter w(o_.logging_start_us);
  for (const std::string& t : topics) w.AddFormat(formats_.at(t));
  // Info messages (the keys PX4's logger writes, plus the simulation's provenance).
  w.AddInfo("sys_name", "PX4");
  w.AddInfo("ver_hw", "AEROSENS_SIM");
  w.AddInfo("ver_sw_branch", kPx4Release);
  w.AddInfoU32("ver_sw_release", kPx4ReleaseWord);
  w.AddInfo("sys_os_name", "aerosens");
  w.AddInfo("sys_toolchain", "aerosens simulate");
  w.AddInfo("ver_data_format", 1);
  w.AddInfo("time_ref_utc", 0);
  for (const auto& [key, value] : log_.metadata) {
    if (value.size() < 200 && key.size() < 200) w.AddInfo("aerosens_" + key, value);
  }
  // Parameters of a PX4 flying wing with control allocation (airframes such as PX4's Skywalker X8:
  // CA_AIRFRAME 1 "Flying Wing", CS0 left elevon, CS1 right elevon) and the logging profile whose
  // topics this file has at full rate (SDLOG_PROFILE bits: default, estimator replay, system
  // identification, high rate).
  w.AddParameter("CA_AIRFRAME", std::int32_t{1});
  w.AddParameter("CA_ROTOR_COUNT", std::int32_t{1});
  w.AddParameter("CA_SV_CS_COUNT", std::int32_t{2});
  w.AddParameter("CA_SV_CS0_TYPE", std::int32_t{5});
  w.AddParameter("CA_SV_CS0_TRQ_P", 0.5f);
  w.AddParameter("CA_SV_CS0_TRQ_R", -0.5f);
  w.AddParameter("CA_SV_CS1_TYPE", std::int32_t{6});
  w.AddParameter("CA_SV_CS1_TRQ_P", 0.5f);
  w.AddParameter("CA_SV_CS1_TRQ_R", 0.5f);
  w.AddParameter("MAV_TYPE", std::int32_t{1});
  w.AddParameter("SDLOG_PROFILE", std::int32_t{1 + 2 + 8 + 16});
  for (const std::string& t : topics) ids_[t] = w.AddLogged(t);
  auto scenario = log_.metadata.find("scenario");
  w.AddLoggedString(
      '6', o_.logging_start_us,
      "aerosens simulate: simulated flight" +
          (scenario != log_.metadata.end() ? " of scenario " + scenario->second : std::string()) +
          ", written as PX4 v1.14 logs it (not a flight controller's log)");

  Ins();
  Gnss();
  LocalPosition();
  Airspeed();
  AirData();
  Controls();
  Status();
  if (truth) Truth();
  if (vanes) Vanes();
  std::sort(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) {
    return a.t_us != b.t_us ? a.t_us < b.t_us : a.order < b.order;
  });
  for (const Pending& p : pending_) w.AddData(p.msg_id, p.record);
  return w;
}

}  // namespace

UlogFileWriter BuildFlightLogUlog(const FlightLog& log, const FlightLogUlogOptions& options) {
  return Builder(log, options).Build();
}

void WriteFlightLogUlog(const FlightLog& log, const std::filesystem::path& path,
                        const FlightLogUlogOptions& options) {
  BuildFlightLogUlog(log, options).WriteFile(path);
}

}  // namespace aerosens
