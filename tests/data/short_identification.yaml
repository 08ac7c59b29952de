# A 40 s identification flight for the command-line and Python fit tests: elevator and throttle
# 3-2-1-1 inputs, an elevator and throttle multisine and a 180 deg turn in a steady wind.
format_version: 1
name: short_identification
aircraft: ../../configs/aircraft/study_flying_wing.yaml
sensors: ../../configs/sensors/low_cost.yaml
sim: {duration_s: 40}
wind:
  profile: {type: steady, wind_ned_m_s: [4.0, 3.0, -0.5]}
maneuvers:
  - {type: 3211, start_s: 2, channel: elevator, amplitude_deg: 12, pulse_width_s: 0.4}
  - {type: 3211, start_s: 6, channel: throttle, amplitude: 0.4, pulse_width_s: 0.8}
  - type: multisine
    start_s: 12
    period_s: 12
    cycles: 2
    f_min_hz: 0.15
    f_max_hz: 2.5
    channels:
      - {channel: elevator, amplitude_deg: 12}
      - {channel: throttle, amplitude: 0.25}
  - {type: turn, start_s: 14, heading_change_deg: 180, rate_deg_s: 12}
