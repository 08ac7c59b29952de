# Where the tuning sends a model error: the airspeed measurement sigma of the EKF (R of the airspeed
# row) against a CL0 error of the estimator's model, in the steady scenario. With a wrong lift model no
# state satisfies every measurement, and the filter leaves the residual where R and Q are loosest: a
# loose airspeed row lets the airspeed (dynamic pressure) absorb the lift error, which moves the
# along-track wind; a tight one forces the angle of attack to take it, which moves the vertical wind.
# The metric lift_error_alpha_share measures the split (1: alpha takes the whole CL0 error).
# Full grid: 6 sigmas (log-spaced, 0.05 to 2 m/s) x 7 CL0 errors = 42 points x 8 seeds = 336 runs.
# Run: aerosens sweep configs/sweeps/tuning_split.yaml -o out/tuning
#      aerosens report out/tuning --metric lift_error_alpha_share --metric rmse_hspeed \
#        --metric rmse_hdir_deg --metric rmse_vertical --metric rmse_wind_vector
# (one heatmap per metric and estimator). Results: docs/method.md §6.4.
format_version: 1
name: tuning_split
description: airspeed measurement sigma against CL0 error in steady wind; where the lift error goes
seed: 2024
replications: 8
settling_time_s: 10
scenario: ../scenarios/steady.yaml
estimators: [ekf, ekf_amae]
design:
  type: grid
factors:
  - name: sigma_airspeed
    target: estimator.ekf.measurement_noise.airspeed_m_s
    mode: value
    levels: [0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
  - name: CL0
    mode: absolute
    levels: [-0.15, -0.09, -0.03, 0.0, 0.03, 0.09, 0.15]
