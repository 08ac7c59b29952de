# The golden study's scenario 2 (../sinusoidal_short.yaml) flown with the integrator before the multirate RK4
# (rk4_fixed: RK4 at 1 kHz).
format_version: 1
name: sinusoidal_short
aircraft: ../../../../configs/aircraft/study_flying_wing.yaml
sensors: ../../../../configs/sensors/low_cost.yaml
estimator: ../../../../configs/estimators/default.yaml
sim:
  {duration_s: 25, dt_s: 0.001, airspeed_m_s: 16.8, altitude_m: 50, heading_deg: 0,
   integrator: {method: rk4_fixed}}
wind:
  profile:
    type: sinusoidal
    mean_ned_m_s: [5.0, 5.0, -1.0]
    amplitude_ned_m_s: [2.0, 2.0, 0.5]
    omega_rad_s: 0.1
    phase_deg: 0
  turbulence: {enabled: true, spec: mil_f_8785c, w20_m_s: 2.2}
