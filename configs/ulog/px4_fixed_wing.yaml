# ULog mapping for a conventional PX4 fixed-wing airframe: ailerons, elevator, rudder (PX4 airframes
# such as "Standard Plane"). Pass it with `--map configs/ulog/px4_fixed_wing.yaml`. Schema: docs/ulog.md.
#
# Each stream lists candidate sources; the first whose topic has data and whose fields all exist is
# used, so one mapping reads logs of PX4 v1.8 to v1.15. Units are PX4's own: rad/s, m/s^2 (specific
# force in FRD body axes), m/s (NED), quaternion [w, x, y, z] rotating FRD body axes into NED.
#
# Control surfaces: deflection_rad = max_deflection * (raw - center) / half_range, signed so that the
# result follows the aero model (core/aircraft/aero_model.h): delta_e > 0 gives a nose-down moment
# (Cmde < 0), delta_a > 0 a positive rolling moment (Clda > 0); with two aileron servos
# delta_a = (delta_right - delta_left) / 2. The signs below assume PX4's default control-surface
# effectiveness (a positive normalized command rolls right / pitches up). CHECK THEM ON YOUR AIRFRAME
# with a ground test: stick back (nose-up command) must give a negative delta_e, stick right a positive
# delta_a; 25 deg is a typical throw, use your measured one.
format_version: 1
name: px4_fixed_wing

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
    # PX4 >= 1.13 control allocation, default "Standard Plane" order: CA_SV_CS0 = left aileron,
    # CA_SV_CS1 = right aileron, CA_SV_CS2 = elevator (normalized -1..1); motor 0..1. Both ailerons
    # take the same sign: PX4 commands them antisymmetrically (positive = trailing edge up on either
    # side), and delta_a = (delta_right - delta_left) / 2.
    - mixing: separate
      aileron_left: {topic: actuator_servos, field: "control[0]", max_deflection_deg: 25}
      aileron_right: {topic: actuator_servos, field: "control[1]", max_deflection_deg: 25}
      elevator: {topic: actuator_servos, field: "control[2]", max_deflection_deg: -25}
      throttle: {topic: actuator_motors, field: "control[0]"}
    # PX4 <= 1.13 mixers: the attitude controller's virtual commands (roll, pitch -1..1, thrust 0..1).
    - mixing: separate
      aileron: {topic: actuator_controls_0, field: "control[0]", max_deflection_deg: 25}
      elevator: {topic: actuator_controls_0, field: "control[1]", max_deflection_deg: -25}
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
