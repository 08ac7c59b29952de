# The refit study (refit_study.yaml) on a log WITHOUT maneuvers (no_maneuvers_scenario.yaml: level,
# straight flight). Level flight holds alpha nearly constant, so the fit cannot separate CL0 from CLalpha
# (nor the vertical wind from alpha without vanes): it must report those pairs as unidentifiable instead of
# returning confident wrong numbers. Otherwise identical to refit_study.yaml, which says:
#   Refit study: simulate the identification scenario with the truth model
# (configs/aircraft/study_flying_wing.yaml) and refit CL0, CLalpha and CD0, jointly with the wind, from a
# prior that has all three wrong (prior_wrong.yaml: CL0 +0.10, CLalpha -1.0, CD0 +0.008).
#   aerosens fit configs/identification/refit_no_maneuvers.yaml -o FITTED_no_maneuvers.yaml
# exits 1 and writes no fitted file (CL0 and CLalpha are NOT IDENTIFIED); add --allow-unidentified to
# write it anyway with the marks in its header (docs/identification.md).
# Keys: docs/identification.md ("Fit config").
format_version: 1
log:
  simulate:
    scenario: no_maneuvers_scenario.yaml
    seed: 1
prior: prior_wrong.yaml
# truth_aircraft: default, the scenario's truth aircraft (for the truth column only)

free: [CL0, CLalpha, CD0]

wind:
  model: piecewise_linear   # the turbulence makes the wind vary: knots every segment_s seconds ...
  segment_s: 0.2
  random_walk_m_s_per_sqrt_s: 0.1   # ... tied by a random-walk prior (Dryden at 50 m: about 0.15)

residuals:
  specific_force: true
  airspeed: true
  vanes: auto               # the scenario's sensors log alpha/beta vanes: used
  moments: false

sigmas:                     # the scenario's sensor noise (configs/sensors/low_cost.yaml)
  accel_m_s2: 0.1
  airspeed_m_s: 1.0
  vane_deg: 1.0

reconstruction:             # flight-path reconstruction with the same noise figures
  enabled: true
  attitude_sigma_deg: 1.0
  gyro_sigma_deg_s: 0.5
  gnss_velocity_sigma_m_s: 0.3
  accel_sigma_m_s2: 0.1

loss: {type: none}

validation:
  fraction: 0.2             # the last 24 s are held out

covariance:
  coloured_residuals: true
  max_lag_s: 2.0

solver:
  max_iterations: 100
