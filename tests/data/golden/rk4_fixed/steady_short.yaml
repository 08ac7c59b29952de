# The golden study's scenario 1 (../steady_short.yaml) flown with the integrator before the multirate RK4
# (rk4_fixed: RK4 at 1 kHz; level flight at 16.8 m/s and 50 m, W = (5, 5, -1) m/s NED plus Dryden turbulence).
format_version: 1
name: steady_short
aircraft: ../../../../configs/aircraft/study_flying_wing.yaml
sensors: ../../../../configs/sensors/low_cost.yaml
estimator: ../../../../configs/estimators/default.yaml
sim:
  {duration_s: 25, dt_s: 0.001, airspeed_m_s: 16.8, altitude_m: 50, heading_deg: 0,
   integrator: {method: rk4_fixed}}
wind:
  profile: {type: steady, wind_ned_m_s: [5.0, 5.0, -1.0]}
  turbulence: {enabled: true, spec: mil_f_8785c, w20_m_s: 2.2}
