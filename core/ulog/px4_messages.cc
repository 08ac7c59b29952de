#include "core/ulog/px4_messages.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace aerosens {
namespace {

struct TopicDefinition {
  std::string_view topic;
  std::string_view fields;  // "type name;" in the msg file's order, msg-file type names
};

// PX4 v1.14 msg files (px4_msgs tag v1.14.0), fields only.
constexpr TopicDefinition kTopics[] = {
    {"sensor_combined",  // msg/SensorCombined.msg
     "uint64 timestamp;float32[3] gyro_rad;uint32 gyro_integral_dt;"
     "int32 accelerometer_timestamp_relative;float32[3] accelerometer_m_s2;"
     "uint32 accelerometer_integral_dt;uint8 accelerometer_clipping;uint8 gyro_clipping;"
     "uint8 accel_calibration_count;uint8 gyro_calibration_count;"},
    {"vehicle_angular_velocity",  // msg/VehicleAngularVelocity.msg
     "uint64 timestamp;uint64 timestamp_sample;float32[3] xyz;float32[3] xyz_derivative;"},
    {"vehicle_attitude",  // msg/VehicleAttitude.msg
     "uint64 timestamp;uint64 timestamp_sample;float32[4] q;float32[4] delta_q_reset;"
     "uint8 quat_reset_counter;"},
    {"vehicle_local_position",  // msg/VehicleLocalPosition.msg
     "uint64 timestamp;uint64 timestamp_sample;bool xy_valid;bool z_valid;bool v_xy_valid;"
     "bool v_z_valid;float32 x;float32 y;float32 z;float32[2] delta_xy;uint8 xy_reset_counter;"
     "float32 delta_z;uint8 z_reset_counter;float32 vx;float32 vy;float32 vz;float32 z_deriv;"
     "float32[2] delta_vxy;uint8 vxy_reset_counter;float32 delta_vz;uint8 vz_reset_counter;"
     "float32 ax;float32 ay;float32 az;float32 heading;float32 delta_heading;"
     "uint8 heading_reset_counter;bool heading_good_for_control;bool xy_global;bool z_global;"
     "uint64 ref_timestamp;float64 ref_lat;float64 ref_lon;float32 ref_alt;float32 dist_bottom;"
     "bool dist_bottom_valid;uint8 dist_bottom_sensor_bitfield;float32 eph;float32 epv;"
     "float32 evh;float32 evv;bool dead_reckoning;float32 vxy_max;float32 vz_max;"
     "float32 hagl_min;float32 hagl_max;"},
    {"sensor_gps", ""},            // msg/SensorGps.msg (below)
    {"vehicle_gps_position", ""},  // the same message (SensorGps.msg: "# TOPICS sensor_gps
                                   // vehicle_gps_position")
    {"airspeed",                   // msg/Airspeed.msg
     "uint64 timestamp;uint64 timestamp_sample;float32 indicated_airspeed_m_s;"
     "float32 true_airspeed_m_s;float32 air_temperature_celsius;float32 confidence;"},
    {"airspeed_validated",  // msg/AirspeedValidated.msg
     "uint64 timestamp;float32 indicated_airspeed_m_s;float32 calibrated_airspeed_m_s;"
     "float32 true_airspeed_m_s;float32 calibrated_ground_minus_wind_m_s;"
     "float32 true_ground_minus_wind_m_s;bool airspeed_sensor_measurement_valid;"
     "int8 selected_airspeed_index;"},
    {"vehicle_air_data",  // msg/VehicleAirData.msg
     "uint64 timestamp;uint64 timestamp_sample;uint32 baro_device_id;float32 baro_alt_meter;"
     "float32 baro_temp_celcius;float32 baro_pressure_pa;float32 rho;uint8 calibration_count;"},
    {"actuator_servos",  // msg/ActuatorServos.msg
     "uint64 timestamp;uint64 timestamp_sample;float32[8] control;"},
    {"actuator_motors",  // msg/ActuatorMotors.msg
     "uint64 timestamp;uint64 timestamp_sample;uint16 reversible_flags;float32[12] control;"},
    {"vehicle_status",  // msg/VehicleStatus.msg
     "uint64 timestamp;uint64 armed_time;uint64 takeoff_time;uint8 arming_state;"
     "uint8 latest_arming_reason;uint8 latest_disarming_reason;uint64 nav_state_timestamp;"
     "uint8 nav_state_user_intention;uint8 nav_state;uint16 failure_detector_status;"
     "uint8 hil_state;uint8 vehicle_type;bool failsafe;bool failsafe_and_user_took_over;"
     "bool gcs_connection_lost;uint8 gcs_connection_lost_counter;"
     "bool high_latency_data_link_lost;bool is_vtol;bool is_vtol_tailsitter;"
     "bool in_transition_mode;bool in_transition_to_fw;uint8 system_type;uint8 system_id;"
     "uint8 component_id;bool safety_button_available;bool safety_off;bool power_input_valid;"
     "bool usb_connected;bool open_drone_id_system_present;bool open_drone_id_system_healthy;"
     "bool parachute_system_present;bool parachute_system_healthy;"
     "bool avoidance_system_required;bool avoidance_system_valid;"
     "bool rc_calibration_in_progress;bool calibration_enabled;bool pre_flight_checks_pass;"},
    {"vehicle_land_detected",  // msg/VehicleLandDetected.msg
     "uint64 timestamp;bool freefall;bool ground_contact;bool maybe_landed;bool landed;"
     "bool in_ground_effect;bool in_descend;bool has_low_throttle;bool vertical_movement;"
     "bool horizontal_movement;bool rotational_movement;bool close_to_ground_or_skipped_check;"
     "bool at_rest;"},
};

constexpr std::string_view kSensorGps =  // msg/SensorGps.msg
    "uint64 timestamp;uint64 timestamp_sample;uint32 device_id;int32 lat;int32 lon;int32 alt;"
    "int32 alt_ellipsoid;float32 s_variance_m_s;float32 c_variance_rad;uint8 fix_type;"
    "float32 eph;float32 epv;float32 hdop;float32 vdop;int32 noise_per_ms;"
    "uint16 automatic_gain_control;uint8 jamming_state;int32 jamming_indicator;"
    "uint8 spoofing_state;float32 vel_m_s;float32 vel_n_m_s;float32 vel_e_m_s;float32 vel_d_m_s;"
    "float32 cog_rad;bool vel_ned_valid;int32 timestamp_time_relative;uint64 time_utc_usec;"
    "uint8 satellites_used;float32 heading;float32 heading_offset;float32 heading_accuracy;"
    "float32 rtcm_injection_rate;uint8 selected_rtcm_instance;";

// msg-file base type -> ULog type name.
std::string UlogTypeName(std::string_view msg_type) {
  static constexpr std::pair<std::string_view, std::string_view> kTypes[] = {
      {"uint64", "uint64_t"}, {"int64", "int64_t"},  {"uint32", "uint32_t"}, {"int32", "int32_t"},
      {"uint16", "uint16_t"}, {"int16", "int16_t"},  {"uint8", "uint8_t"},   {"int8", "int8_t"},
      {"float32", "float"},   {"float64", "double"}, {"bool", "bool"},       {"char", "char"}};
  for (const auto& [msg, ulog] : kTypes) {
    if (msg == msg_type) return std::string(ulog);
  }
  throw std::logic_error("PX4 messages: unknown msg type '" + std::string(msg_type) + "'");
}

}  // namespace

std::vector<std::string_view> Px4TopicNames() {
  std::vector<std::string_view> names;
  for (const TopicDefinition& t : kTopics) names.push_back(t.topic);
  return names;
}

UlogWriterFormat Px4LayOut(std::string_view topic, std::string_view msg_fields) {
  std::vector<UlogWriterField> fields;
  std::size_t start = 0;
  while (start < msg_fields.size()) {
    std::size_t end = msg_fields.find(';', start);
    if (end == std::string_view::npos) end = msg_fields.size();
    const std::string_view item = msg_fields.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    const std::size_t space = item.find(' ');
    std::string_view type = item.substr(0, space);
    UlogWriterField f;
    f.name = std::string(item.substr(space + 1));
    if (const std::size_t bracket = type.find('['); bracket != std::string_view::npos) {
      f.array_size = std::stoul(std::string(type.substr(bracket + 1)));
      type = type.substr(0, bracket);
    }
    f.type = UlogTypeName(type);
    fields.push_back(f);
  }
  // Largest element type first, the msg file's order kept among equal sizes.
  std::stable_sort(
      fields.begin(), fields.end(), [](const UlogWriterField& a, const UlogWriterField& b) {
        return UlogTypeSize(UlogTypeFromName(a.type)) > UlogTypeSize(UlogTypeFromName(b.type));
      });
  UlogWriterFormat unpadded = MakeUlogWriterFormat(std::string(topic), fields);
  if (unpadded.size % 8 != 0) fields.push_back({"uint8_t", "_padding0", 8 - unpadded.size % 8});
  return MakeUlogWriterFormat(std::string(topic), std::move(fields));
}

UlogWriterFormat Px4TopicFormat(std::string_view topic) {
  for (const TopicDefinition& t : kTopics) {
    if (t.topic == topic) return Px4LayOut(topic, t.fields.empty() ? kSensorGps : t.fields);
  }
  throw std::logic_error("PX4 messages: no definition of topic '" + std::string(topic) + "'");
}

}  // namespace aerosens
