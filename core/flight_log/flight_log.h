// FlightLog: the one currency between the simulator, the estimators and identification.
//
// A struct of arrays: every sensor stream keeps its own timestamps (seconds from the start of the log)
// and rate; each stream's Columns() lists all its vectors, timestamps first, for code that treats
// them alike (clear, reserve, drop rows). Truth and the wind profile are optional (absent in a real
// flight); vanes are optional (logged by the simulator for the direct-calculation baseline; the EKF
// never reads them). GNSS may be irregular or have dropouts. All angles in radians, velocities in m/s, specific force in m/s^2,
// frames as in docs/method.md §1. The CSV form is documented in docs/file-formats.md.
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace aerosens {

inline constexpr int kFlightLogFormatVersion = 1;

// Inertial navigation system: gyro rates, attitude and accelerometer specific force (body axes).
struct InsStream {
  std::vector<double> t;
  std::vector<double> p, q, r;          // rad/s
  std::vector<double> psi, theta, phi;  // rad
  std::vector<double> ax, ay, az;       // m/s^2, non-gravitational acceleration
  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &p, &q, &r, &psi, &theta, &phi, &ax, &ay, &az}; }
};

// GNSS ground velocity in NED.
struct GnssStream {
  std::vector<double> t;
  std::vector<double> vn, ve, vd;  // m/s
  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &vn, &ve, &vd}; }
};

// Air data system: scalar true airspeed.
struct AirspeedStream {
  std::vector<double> t;
  std::vector<double> v;  // m/s
  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &v}; }
};

// Flow-angle vanes (optional; baseline only).
struct VaneStream {
  std::vector<double> t;
  std::vector<double> alpha, beta;  // rad
  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &alpha, &beta}; }
};

// Commanded controls after mixing: virtual aileron and elevator (rad) and throttle (0..1).
struct ControlStream {
  std::vector<double> t;
  std::vector<double> delta_a, delta_e, delta_p;
  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &delta_a, &delta_e, &delta_p}; }
};

// Simulator truth (optional).
struct TruthStream {
  std::vector<double> t;
  std::vector<double> pn, pe, pd;       // m, NED position
  std::vector<double> vn, ve, vd;       // m/s, ground velocity, NED
  std::vector<double> u, v, w;          // m/s, air-relative velocity in body axes
  std::vector<double> p, q, r;          // rad/s
  std::vector<double> psi, theta, phi;  // rad
  std::vector<double> ax, ay, az;       // m/s^2, specific force in body axes (accelerometer truth)
  std::vector<double> wn, we, wd;       // m/s, total wind (profile + turbulence), NED
  std::vector<double> wn_profile, we_profile, wd_profile;  // m/s, deterministic profile alone
  std::vector<double> airspeed, alpha, beta;               // m/s, rad, rad
  std::vector<double> cl, cd;  // lift and drag coefficients of the truth model
  std::size_t size() const { return t.size(); }
  auto Columns() {
    return std::array{&t,          &pn,       &pe,    &pd,   &vn, &ve,  &vd,         &u,
                      &v,          &w,        &p,     &q,    &r,  &psi, &theta,      &phi,
                      &ax,         &ay,       &az,    &wn,   &we, &wd,  &wn_profile, &we_profile,
                      &wd_profile, &airspeed, &alpha, &beta, &cl, &cd};
  }
};

// The autopilot's own wind estimate from a real log (optional; for comparison only, never an
// estimator input). wd is NaN when the autopilot estimates horizontal wind only (PX4).
struct AutopilotWindStream {
  std::vector<double> t;
  std::vector<double> wn, we, wd;  // m/s, NED
  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &wn, &we, &wd}; }
};

// The autopilot's flight state from a real log (optional): landed = 1 while it reports the aircraft
// on the ground (PX4: vehicle_land_detected.landed), 0 while flying. Airborne segments
// (flight_segments.h) leave out the landed time.
struct FlightStateStream {
  std::vector<double> t;
  std::vector<double> landed;  // 1 landed, 0 flying
  std::size_t size() const { return t.size(); }
  auto Columns() { return std::array{&t, &landed}; }
};

// Read-only pointers to a stream's columns (Columns() serves code that modifies them).
template <typename Stream>
auto ConstColumns(const Stream& stream) {
  const auto columns = const_cast<Stream&>(stream).Columns();
  std::array<const std::vector<double>*, std::tuple_size_v<decltype(columns)>> out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = columns[i];
  return out;
}

struct FlightLog {
  // Free-form provenance written as "# key: value" header lines (scenario, seed, aerosens version...).
  std::map<std::string, std::string> metadata;
  InsStream ins;
  GnssStream gnss;
  AirspeedStream airspeed;
  ControlStream controls;
  VaneStream vanes;   // empty when the log has no vanes
  TruthStream truth;  // empty when the log has no truth (a real flight)
  AutopilotWindStream
      autopilot_wind;              // empty unless a real log carried the autopilot's wind estimate
  FlightStateStream flight_state;  // empty unless a real log carried the landed state

  bool has_vanes() const { return vanes.size() > 0; }
  bool has_truth() const { return truth.size() > 0; }
  bool has_autopilot_wind() const { return autopilot_wind.size() > 0; }
  bool has_flight_state() const { return flight_state.size() > 0; }
};

}  // namespace aerosens
