// A FlightLog written as the ULog file a PX4 v1.14 fixed-wing (flying wing) flight would log
// (docs/ulog.md, "Simulated flights as ULog files"): the topics the converter (ulog_convert.h) and
// the default mappings read, with PX4's message definitions (core/ulog/px4_messages.h), units,
// frames, quaternion convention and microsecond timestamps.
//
// Topics and what fills them (every topic at the timestamps of the FlightLog stream it comes from,
// i.e. the simulator's sensor rates; PX4 itself publishes the IMU topics faster):
//   sensor_combined, vehicle_angular_velocity, vehicle_attitude   the INS stream (rates, specific
//       force in FRD body axes, attitude as the Hamilton quaternion [w, x, y, z] rotating FRD body
//       axes into NED)
//   sensor_gps, vehicle_gps_position       the GNSS stream (NED velocity; position from the truth)
//   vehicle_local_position                 the truth position and velocity, 10 Hz (EKF2's output)
//   airspeed                               the airspeed stream (true airspeed; indicated from it)
//   airspeed_validated                     every airspeed sample at 10 Hz (airspeed_selector's rate)
//   vehicle_air_data                       truth altitude, ISA pressure and temperature, 10 Hz
//   actuator_servos, actuator_motors       the controls stream mapped onto the flying wing's
//       control allocation (CA_SV_CS0 = left elevon, CA_SV_CS1 = right elevon, normalized -1..1,
//       positive = trailing edge up; motor 0 = throttle 0..1)
//   vehicle_status, vehicle_land_detected  armed, position mode, fixed wing; not landed; 1 Hz
// and two topics that PX4 does not have, named aerosens_* (any ULog tool shows them as topics):
//   aerosens_truth (the simulator's truth, float64) and aerosens_vanes (flow-angle vanes).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>
#include <string_view>

#include "core/flight_log/flight_log.h"
#include "core/ulog/ulog_writer.h"

namespace aerosens {

inline constexpr std::string_view kUlogTruthTopic = "aerosens_truth";
inline constexpr std::string_view kUlogVanesTopic = "aerosens_vanes";
// Fields of aerosens_truth after `timestamp`, one per TruthStream column after `t` (same order).
inline constexpr std::array<std::string_view, 29> kUlogTruthFields = {"pn_m",
                                                                      "pe_m",
                                                                      "pd_m",
                                                                      "vn_m_s",
                                                                      "ve_m_s",
                                                                      "vd_m_s",
                                                                      "u_m_s",
                                                                      "v_m_s",
                                                                      "w_m_s",
                                                                      "p_rad_s",
                                                                      "q_rad_s",
                                                                      "r_rad_s",
                                                                      "psi_rad",
                                                                      "theta_rad",
                                                                      "phi_rad",
                                                                      "ax_m_s2",
                                                                      "ay_m_s2",
                                                                      "az_m_s2",
                                                                      "wn_m_s",
                                                                      "we_m_s",
                                                                      "wd_m_s",
                                                                      "wn_profile_m_s",
                                                                      "we_profile_m_s",
                                                                      "wd_profile_m_s",
                                                                      "airspeed_m_s",
                                                                      "alpha_rad",
                                                                      "beta_rad",
                                                                      "cl",
                                                                      "cd"};

struct FlightLogUlogOptions {
  // Full elevon throw in rad: a normalized servo command of +-1 (the aircraft's limits).
  double elevon_max_rad = 30.0 * std::numbers::pi / 180.0;
  // The logging start on the flight controller's clock (the header timestamp); the log's t = 0 is
  // 0.5 s later.
  std::uint64_t logging_start_us = 20'000'000;
  // The local frame's origin (PX4 SITL's default home); altitude 0 m AMSL at pd = 0.
  double home_lat_deg = 47.397742;
  double home_lon_deg = 8.545594;
  bool write_truth = true;  // aerosens_truth, when the log has truth
  bool write_vanes = true;  // aerosens_vanes, when the log has vanes
  // Topics left out (to produce logs that lack a stream, for tests of the converter's messages).
  std::set<std::string, std::less<>> omit_topics;
};

// Builds the file in memory. InputError when the log has no INS samples.
UlogFileWriter BuildFlightLogUlog(const FlightLog& log, const FlightLogUlogOptions& options = {});
// Writes it atomically.
void WriteFlightLogUlog(const FlightLog& log, const std::filesystem::path& path,
                        const FlightLogUlogOptions& options = {});

}  // namespace aerosens
