# Survey flight: a two-minute calibration block of excitation, then five minutes of straight legs
# joined by 180-degree turns, in the study's steady wind W = (5, 5, -1) m/s NED (a 1 m/s updraft) with
# Dryden turbulence (W20 = 2.2 m/s, as in steady.yaml).
#
# The calibration block (0-120 s) is the excitation of identification.yaml: 3-2-1-1 steps and
# multisines on elevator and throttle (the angle of attack varies at different airspeeds and load
# factors, which separates a lift-coefficient offset from the angle of attack and the vertical wind),
# aileron doublets, and two 30 s orbits (every heading against the fixed wind, which separates a drag
# offset from the along-track wind). From 120 s on the aircraft flies what a mapping mission flies:
# legs of about 50 s at 16.8 m/s, each joined to the next by a 180-degree turn at 12 deg/s. The offset
# states of the `ekf_offsets` estimator are learned in the block and carried through the legs; the
# metrics of a run on this scenario cover the legs only (sim.metrics_start_s). docs/method.md §6.3.
format_version: 1
name: survey
description: 120 s calibration block (3-2-1-1s, multisines, orbits), then 300 s of straight legs and 180-degree turns in steady wind and turbulence
aircraft: ../aircraft/study_flying_wing.yaml
sensors: ../sensors/low_cost.yaml
estimator: ../estimators/default.yaml

sim:
  duration_s: 420         # 120 s calibration + 300 s of legs
  dt_s: 0.001
  airspeed_m_s: 16.8
  altitude_m: 50
  heading_deg: 0
  metrics_start_s: 125    # the legs: after the block and its last doublet (114-116 s) have settled

wind:
  profile:
    type: steady
    wind_ned_m_s: [5.0, 5.0, -1.0]
  turbulence:
    enabled: true
    spec: mil_f_8785c
    w20_m_s: 2.2

maneuvers:
  # --- calibration block, 0-120 s (as identification.yaml) ---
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
  # --- survey legs, 120-420 s: straight legs joined by 180-degree turns (15 s each) ---
  - {type: turn, start_s: 170, heading_change_deg: 180, rate_deg_s: 12}
  - {type: turn, start_s: 235, heading_change_deg: -180, rate_deg_s: 12}
  - {type: turn, start_s: 300, heading_change_deg: 180, rate_deg_s: 12}
  - {type: turn, start_s: 365, heading_change_deg: -180, rate_deg_s: 12}
