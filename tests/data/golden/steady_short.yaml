# Golden study, scenario 1: the steady-wind flight of configs/scenarios/steady.yaml shortened to 25 s
# (level flight at 16.8 m/s and 50 m, W = (5, 5, -1) m/s NED plus Dryden turbulence at W20 = 2.2 m/s).
format_version: 1
name: steady_short
aircraft: ../../../configs/aircraft/study_flying_wing.yaml
sensors: ../../../configs/sensors/low_cost.yaml
estimator: ../../../configs/estimators/default.yaml
sim: {duration_s: 25, dt_s: 0.001, airspeed_m_s: 16.8, altitude_m: 50, heading_deg: 0}
wind:
  profile: {type: steady, wind_ned_m_s: [5.0, 5.0, -1.0]}
  turbulence: {enabled: true, spec: mil_f_8785c, w20_m_s: 2.2}
