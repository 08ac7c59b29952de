# Identification scenario: 120 s of flight at 16.8 m/s and 50 m with excitation for aerodynamic-model
# identification (docs/identification.md). The autopilot flies throughout (docs/simulator.md); the
# maneuvers are offsets on its outputs and heading-command changes:
#   - 3-2-1-1 and doublet inputs on elevator, aileron and throttle (Koehler's multistep; Klein & Morelli,
#     "Aircraft System Identification", 2006, ch. 9): short, broadband, they separate intercepts from
#     slopes (CL0 from CLalpha) and thrust from drag;
#   - orthogonal multisines (Morelli 2003) on elevator, aileron and throttle, 0.15 to 2.5 Hz, in
#     wings-level flight and again inside the orbits. The elevator amplitude is large (12 deg) because
#     the autopilot's pitch loop counteracts it: the angle of attack still varies by only about 1.7 deg
#     (standard deviation over the run), and it is this variation, against the turbulence-driven error
#     of the computed alpha (about 0.13 deg), that determines how well CLalpha is separated from CL0;
#   - a right and a left orbit (360 deg each, about 20 deg of bank): heading changes separate the
#     horizontal wind (fixed in NED) from airspeed and drag errors (fixed in body axes), and the bank
#     projects the vertical wind onto the sideslip, which separates it from the angle of attack.
# Wind: the steady scenario's wind (5, 5, -1) m/s NED plus the default Dryden turbulence.
format_version: 1
name: identification
description: 120 s of identification maneuvers (3-2-1-1, doublets, multisines, two orbits) in steady wind and turbulence
aircraft: ../aircraft/study_flying_wing.yaml   # truth model (docs/method.md §2)
sensors: ../sensors/low_cost.yaml              # docs/method.md §3 noise and rates (vanes logged)
estimator: ../estimators/default.yaml

sim:
  duration_s: 120
  dt_s: 0.001
  airspeed_m_s: 16.8
  altitude_m: 50
  heading_deg: 0

wind:
  profile:
    type: steady
    wind_ned_m_s: [5.0, 5.0, -1.0]
  turbulence:            # MIL-F-8785C, W20 = 2.2 m/s: mean absolute gust about 0.5 m/s (docs/wind-model.md)
    enabled: true
    spec: mil_f_8785c
    w20_m_s: 2.2

maneuvers:
  # Wings level: multisteps on each channel, then a three-channel multisine.
  - {type: 3211, start_s: 3, channel: elevator, amplitude_deg: 12, pulse_width_s: 0.4}
  - {type: doublet, start_s: 7, channel: aileron, amplitude_deg: 8, pulse_width_s: 0.5}
  - {type: 3211, start_s: 9, channel: throttle, amplitude: 0.4, pulse_width_s: 1.0}
  - type: multisine
    start_s: 16
    period_s: 12
    cycles: 2
    f_min_hz: 0.15
    f_max_hz: 2.5
    channels:
      - {channel: elevator, amplitude_deg: 12}
      - {channel: aileron, amplitude_deg: 5}
      - {channel: throttle, amplitude: 0.25}
  # Right orbit (12 deg/s, about 20 deg of bank) with elevator and throttle excitation in the bank.
  - {type: orbit, start_s: 41, duration_s: 30, rate_deg_s: 12}
  - type: multisine
    start_s: 43
    period_s: 12
    cycles: 2
    f_min_hz: 0.15
    f_max_hz: 2.5
    channels:
      - {channel: elevator, amplitude_deg: 12}
      - {channel: throttle, amplitude: 0.25}
  - {type: 3211, start_s: 68, channel: elevator, amplitude_deg: 12, pulse_width_s: 0.3}
  # Wings level: a long throttle multistep (airspeed changes), then a left orbit with a multisine.
  - {type: 3211, start_s: 72, channel: throttle, amplitude: 0.4, pulse_width_s: 1.0}
  - {type: orbit, start_s: 80, duration_s: 30, rate_deg_s: -12}
  - type: multisine
    start_s: 82
    period_s: 12
    cycles: 2
    f_min_hz: 0.15
    f_max_hz: 2.5
    channels:
      - {channel: elevator, amplitude_deg: 12}
      - {channel: aileron, amplitude_deg: 4}
      - {channel: throttle, amplitude: 0.25}
  - {type: 3211, start_s: 108, channel: elevator, amplitude_deg: 12, pulse_width_s: 0.4}
  - {type: doublet, start_s: 114, channel: aileron, amplitude_deg: 8, pulse_width_s: 0.5}
