# Default wind-estimator settings (docs/method.md explains every value; keys in docs/config-reference.md).
# EKF of docs/method.md §6, AMAE of §7, direct calculation of §8.
format_version: 1
name: default
ekf:
  # R: 1-sigma of each observation row = the sensor sigmas of docs/method.md §3.
  measurement_noise:
    gnss_vn_m_s: 0.3
    gnss_ve_m_s: 0.3
    gnss_vd_m_s: 0.3
    p_deg_s: 0.5
    q_deg_s: 0.5
    r_deg_s: 0.5
    psi_deg: 1.0
    theta_deg: 1.0
    phi_deg: 1.0
    ax_m_s2: 0.1
    ay_m_s2: 0.1
    az_m_s2: 0.1
    airspeed_m_s: 1.0
  # Q: continuous white-noise densities (per sqrt(Hz)); Q = diag(q^2) dt.
  process_noise:
    u_m_s2: 0.05
    v_m_s2: 0.05
    w_m_s2: 0.05
    p_rad_s2: 0.02
    q_rad_s2: 0.02
    r_rad_s2: 0.02
    psi_rad_s: 0.002
    theta_rad_s: 0.002
    phi_rad_s: 0.002
    wind_n_m_s2: 0.2
    wind_e_m_s2: 0.2
    wind_d_m_s2: 0.25
    wind_couples_air_velocity: true
  # P0: 1-sigma initial uncertainty.
  initial_sigma:
    u_m_s: 1.0
    v_m_s: 1.0
    w_m_s: 1.0
    p_deg_s: 1.0
    q_deg_s: 1.0
    r_deg_s: 1.0
    psi_deg: 2.0
    theta_deg: 2.0
    phi_deg: 2.0
    wind_n_m_s: 2.0
    wind_e_m_s: 2.0
    wind_d_m_s: 2.0
  initial_alpha_from_lift: true
  altitude_m: 50.0
  pd_check_interval_steps: 10
  max_prediction_step_s: 0.02
amae:
  enabled: true
  long_window_s: 15.0
  short_window_s: 1.0
  threshold_m_s: 0.5
  gain_per_m_s: 1.0
  weight_long: 0.4
  weight_short: 0.4
  weight_raw: 0.2
direct:
  enabled: true
  gnss_alignment: interpolate
# EKF with coefficient-offset states (estimates ekf_offsets, ekf_offsets_amae; docs/method.md §6.2):
# a separate filter with the ekf settings above plus one random-walk state per listed coefficient,
# added to that coefficient of the estimator's model. Supported: CL0, CD0, CLalpha, Cm0, CYbeta.
offsets:
  enabled: true
  # The state over each ekf step: taylor (x + h f + h^2/2 A f + h^3/6 A^2 f, A = df/dx) or euler
  # (sub-steps of max_prediction_step_s); forward Euler at 10 ms leaves a maneuver bias in the offsets.
  state_integration: taylor
  max_prediction_step_s: 0.005   # s, the euler sub-step (unused by taylor)
  coefficients:
    # process_noise_per_sqrt_s: random-walk density q (Q = q^2 dt); initial_sigma: prior 1-sigma.
    CL0: {process_noise_per_sqrt_s: 1.0e-4, initial_sigma: 0.1}
    CD0: {process_noise_per_sqrt_s: 2.0e-5, initial_sigma: 0.01}
