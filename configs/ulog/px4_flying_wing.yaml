# ULog mapping for a PX4 flying wing with elevons (the study's Skywalker X8 class; PX4 airframes such
# as "Generic Flying Wing"). It is the default of `aerosens log convert`, `aerosens estimate` and
# `aerosens fit` for .ulg files and is compiled into the program. Schema: docs/ulog.md.
#
# Each stream lists candidate sources; the first whose topic has data and whose fields all exist is
# used, so one mapping reads logs of PX4 v1.8 to v1.15. Units are PX4's own: rad/s, m/s^2 (specific
# force in FRD body axes), m/s (NED), quaternion [w, x, y, z] rotating FRD body axes into NED.
#
# Control surfaces: deflection_rad = max_deflection * (raw - center) / half_range, signed so that the
# result follows the aero model (core/aircraft/aero_model.h): delta_e > 0 gives a nose-down moment
# (Cmde < 0), delta_a > 0 a right-wing-down rolling moment (Clda > 0). Elevons are mixed as docs/method.md §2,
# delta_a = (delta_R - delta_L) / 2, delta_e = (delta_R + delta_L) / 2. With those coefficient signs the
# formula's delta_R is the surface whose trailing-edge-down deflection rolls right and pitches down,
# which physically is the LEFT elevon (and delta_L the right one): so PX4's left elevon feeds `right`
# below, its right elevon feeds `left`, both with trailing edge down positive.
# The signs follow PX4's control allocation for a flying wing (v1.13 and later; docs/ulog.md, "Control
# surfaces"): CA_SV_CS0 is the left elevon (type 5, torque roll -0.5, pitch +0.5), CA_SV_CS1 the right
# one (type 6, roll +0.5, pitch +0.5), so a positive normalized command is trailing edge up. A servo
# mounted reversed and not corrected in PX4 breaks this: check once with a ground test (stick back
# gives a negative delta_e, stick right a positive delta_a in the converted log). 30 deg is the X8
# elevon limit (configs/aircraft/*.yaml limits.elevon_max_deg); use your measured throw.
format_version: 1
name: px4_flying_wing

ins:
  time_base: rates                 # INS samples at the body-rate timestamps
  rates:
    - {topic: vehicle_angular_velocity, fields: ["xyz[0]", "xyz[1]", "xyz[2]"]}   # PX4 >= 1.11
    - {topic: sensor_combined, fields: ["gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]"]}
    - {topic: vehicle_attitude, fields: [rollspeed, pitchspeed, yawspeed]}        # PX4 <= 1.10
  specific_force:
    - {topic: sensor_combined, fields: ["accelerometer_m_s2[0]", "accelerometer_m_s2[1]", "accelerometer_m_s2[2]"]}
    - {topic: vehicle_acceleration, fields: ["xyz[0]", "xyz[1]", "xyz[2]"]}
  attitude:
    - {topic: vehicle_attitude, quaternion: ["q[0]", "q[1]", "q[2]", "q[3]"]}

gnss:                              # raw GNSS velocity first: the estimators model GNSS noise
  sources:
    - {topic: vehicle_gps_position, fields: [vel_n_m_s, vel_e_m_s, vel_d_m_s], valid_field: vel_ned_valid}
    - {topic: sensor_gps, fields: [vel_n_m_s, vel_e_m_s, vel_d_m_s], valid_field: vel_ned_valid}
    - {topic: vehicle_local_position, fields: [vx, vy, vz], valid_field: v_xy_valid}

airspeed:                          # negative true airspeeds are dropped (counted in the notes)
  choose: densest                  # the sensor's own topic (PX4 logs airspeed_validated at 10 Hz or less)
  sources:
    - {topic: airspeed_validated, field: true_airspeed_m_s}
    - {topic: airspeed, field: true_airspeed_m_s}

controls:
  sources:
    # PX4 >= 1.13 control allocation: normalized servo commands -1..1, CA_SV_CS0 = left elevon,
    # CA_SV_CS1 = right elevon (see the header for why they feed `right` and `left`); motor 0..1.
    - mixing: elevons
      right: {topic: actuator_servos, field: "control[0]", max_deflection_deg: -30}
      left: {topic: actuator_servos, field: "control[1]", max_deflection_deg: -30}
      throttle: {topic: actuator_motors, field: "control[0]"}
    # PX4 <= 1.13 mixers: the attitude controller's virtual commands (roll, pitch -1..1, thrust 0..1)
    # before the elevon mixer, i.e. virtual aileron and elevator at full throw.
    - mixing: separate
      aileron: {topic: actuator_controls_0, field: "control[0]", max_deflection_deg: 30}
      elevator: {topic: actuator_controls_0, field: "control[1]", max_deflection_deg: -30}
      throttle: {topic: actuator_controls_0, field: "control[3]"}

wind:                              # the autopilot's estimate, kept for comparison only
  required: false
  sources:
    - {topic: wind, fields: [windspeed_north, windspeed_east]}
    - {topic: wind_estimate, fields: [windspeed_north, windspeed_east]}

flight_state:                      # the land detector: landed time is not airborne (segments)
  required: false
  sources:
    - {topic: vehicle_land_detected, field: landed}

air_data:                          # mean altitude and density, written to the log metadata
  required: false
  altitude:
    - {topic: vehicle_air_data, field: baro_alt_meter}
    - {topic: sensor_combined, field: baro_alt_meter}
  density:
    - {topic: vehicle_air_data, field: rho}
