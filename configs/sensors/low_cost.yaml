# Low-cost avionics of the study (docs/method.md §3): 1-sigma Gaussian white noise at the rates of
# the docs/method.md §3 table, no bias, unit scale factor. Every key is optional; an absent key takes the
# same default as here. Measurement model per quantity: y = scale_factor * x + bias + noise * N(0, 1).
# Rates must be integer divisors of the simulation rate (1 / sim.dt_s, default 1000 Hz).
# Schema: docs/file-formats.md ("Sensors config"). Degrees only in keys ending in _deg (angles) and _deg_s
# (angular rates).
format_version: 1

ins:                            # inertial navigation system (docs/method.md §3, rows "INS")
  rate_hz: 100                  # docs/method.md §3: 100 Hz
  gyro_noise_deg_s: 0.5         # docs/method.md §3: body rates p, q, r, 0.5 deg/s
  gyro_bias_p_deg_s: 0.0
  gyro_bias_q_deg_s: 0.0
  gyro_bias_r_deg_s: 0.0
  gyro_scale_factor: 1.0
  attitude_noise_deg: 1.0       # docs/method.md §3: attitude psi, theta, phi, 1 deg
  attitude_bias_psi_deg: 0.0
  attitude_bias_theta_deg: 0.0
  attitude_bias_phi_deg: 0.0
  attitude_scale_factor: 1.0
  accel_noise_m_s2: 0.1         # docs/method.md §3: specific force a_x, a_y, a_z, 0.1 m/s^2
  accel_bias_x_m_s2: 0.0
  accel_bias_y_m_s2: 0.0
  accel_bias_z_m_s2: 0.0
  accel_scale_factor: 1.0

gnss:                           # ground velocity in NED (docs/method.md §3, row "GNSS")
  rate_hz: 10                   # docs/method.md §3: 10 Hz (the flight test ran at 5 Hz)
  velocity_noise_m_s: 0.3       # docs/method.md §3: 0.3 m/s on each of v_n, v_e, v_d
  velocity_bias_n_m_s: 0.0
  velocity_bias_e_m_s: 0.0
  velocity_bias_d_m_s: 0.0
  velocity_scale_factor: 1.0
  dropout_probability: 0.0      # our option (not in the source study): probability that an epoch is lost
  timestamp_jitter_s: 0.0       # our option: maximum random delay of an epoch, < 1 / rate_hz

airspeed:                       # air data system, scalar true airspeed (docs/method.md §3, row "ADS")
  rate_hz: 100                  # docs/method.md §3: 100 Hz
  noise_m_s: 1.0                # docs/method.md §3: 1 m/s
  bias_m_s: 0.0
  scale_factor: 1.0

vanes:                          # alpha/beta vanes (docs/method.md §3, optional row): for the direct-calculation
  enabled: true                 # baseline only (docs/method.md §8); the EKF never reads them
  rate_hz: 100                  # docs/method.md §3: 100 Hz
  noise_deg: 1.0                # docs/method.md §3: 1 deg ("our assumption")
  alpha_bias_deg: 0.0
  beta_bias_deg: 0.0
  scale_factor: 1.0
