# Abruptly changing wind scenario
# Simulated flight of docs/method.md §4: level flight at 16.8 m/s and 50 m for 90 s, held by the
# autopilot (airspeed by throttle, altitude by elevator, heading by aileron) from a trimmed state,
# integrated with RK4 (2 ms steps through the 1 kHz wind samples; sim.integrator). Wind: a logistic step from (2, 2, -1) to (7, 7, -2) m/s centred at 35 s (docs/method.md §5) plus Dryden turbulence.
# Keys, units and defaults: docs/simulator.md.
format_version: 1
name: abrupt
aircraft: ../aircraft/study_flying_wing.yaml   # truth model (docs/method.md §2)
sensors: ../sensors/low_cost.yaml              # docs/method.md §3 noise and rates
estimator: ../estimators/default.yaml          # EKF / AMAE / direct settings (docs/method.md §6-8)

sim:
  duration_s: 90          # docs/method.md §5: 90 s runs
  dt_s: 0.001             # docs/method.md §4: 1 kHz wind and sensor samples (RK4 at 2 ms)
  airspeed_m_s: 16.8      # docs/method.md §4
  altitude_m: 50          # docs/method.md §4
  heading_deg: 0

wind:
  profile:
    type: abrupt            # docs/method.md §5: s(t) = 1 / (1 + exp(-0.7 (t - 35)))
    t_center_s: 35
    steepness_1_s: 0.7
    start_ned_m_s: [2.0, 2.0, -1.0]     # W = start + step s(t)
    step_ned_m_s: [5.0, 5.0, -1.0]
  # Dryden turbulence, MIL-F-8785C low-altitude form (docs/method.md §5). W20 = 2.2 m/s gives at 50 m
  # sigma_u = sigma_v = 0.351 m/s, sigma_w = 0.220 m/s, L_u = L_v = 202.3 m, L_w = 50 m: the study's
  # disturbance, a mean absolute gust of about 0.5 m/s (the wind model's default; calibration table in
  # docs/wind-model.md, "Default intensity").
  turbulence:
    enabled: true
    spec: mil_f_8785c
    w20_m_s: 2.2
