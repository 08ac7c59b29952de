// PX4 uORB message definitions of release v1.14 for the topics `aerosens simulate` writes into a
// ULog file, and PX4's rule for laying them out in the log's format messages.
//
// The fields (names, types, order) are those of PX4-Autopilot v1.14's msg/*.msg files as published in
// PX4's px4_msgs repository, tag v1.14.0 ("px4_msgs v1.14.0 (PX4 Autopilot v1.14)"): SensorCombined,
// VehicleAngularVelocity, VehicleAttitude, VehicleLocalPosition, SensorGps (topics sensor_gps and
// vehicle_gps_position), Airspeed, AirspeedValidated, VehicleAirData, ActuatorServos,
// ActuatorMotors, VehicleStatus, VehicleLandDetected (constants left out: they are not logged).
//
// Layout: PX4's message generator orders the fields of a message by the size of their element type,
// largest first, keeping the msg file's order among fields of the same size, and pads the message
// with a trailing `uint8_t[n] _padding0` to a multiple of 8 bytes; the logger writes that layout as
// the topic's format and leaves the trailing padding out of data messages. (Checked against the
// format messages of real PX4 logs: e.g. vehicle_attitude "uint64_t timestamp;float[4] q;
// float[4] delta_q_reset;uint8_t quat_reset_counter;uint8_t[7] _padding0;" in a v1.11 log.)
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/ulog/ulog_writer.h"

namespace aerosens {

// The PX4 release whose definitions these are.
inline constexpr std::string_view kPx4Release = "v1.14.0";
inline constexpr std::uint32_t kPx4ReleaseWord = 0x010E00FF;  // ver_sw_release: v1.14.0, release

// Topic names with a definition here.
std::vector<std::string_view> Px4TopicNames();

// The topic's format as PX4 v1.14 logs it (ordered and padded as above). std::logic_error for a
// topic without a definition here.
UlogWriterFormat Px4TopicFormat(std::string_view topic);

// PX4's layout of msg-file fields ("uint64", "float32[3]" ... as in a .msg file): exposed for the
// tests.
UlogWriterFormat Px4LayOut(std::string_view topic, std::string_view msg_fields);

}  // namespace aerosens
