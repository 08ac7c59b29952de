# Model error mastered online: the study's one-at-a-time coefficient errors in the estimator's model
# (the truth always flies the nominal model), flown on the survey flight (configs/scenarios/survey.yaml:
# a 120 s calibration block, then 300 s of straight legs and turns; the metrics cover the legs only),
# with the plain EKF, its AMAE output, the direct calculation and the EKF with coefficient-offset
# states (CL0, CD0 and CLalpha offsets: configs/estimators/offsets_with_lift_slope.yaml).
#   CL0      -0.15 to +0.15 in steps of 0.03
#   CLalpha  -1 to +4 in steps of 1 (per rad)
#   CD0      -0.010 to +0.010 in steps of 0.002
# The scenario factor is crossed with the others (`across: [scenario]`): every coefficient level is
# flown in both scenarios, each against its own zero-error point. 16 seeds per point, common random
# numbers. 2 x 26 points, 832 runs; about two minutes on 2 cores.
# Run: aerosens sweep configs/sweeps/robust_study.yaml -o out/robust && aerosens report out/robust
# Results and their reading: docs/method.md §6.3.
format_version: 1
name: robust_study
description: coefficient errors of the estimator's model on the survey and the steady flight, plain EKF against the EKF with offset states
seed: 2024
replications: 16
settling_time_s: 10
estimator: ../estimators/offsets_with_lift_slope.yaml
estimators: [direct, ekf, ekf_amae, ekf_offsets]
design:
  type: oat
  across: [scenario]         # the one-at-a-time block in each scenario
factors:
  - name: scenario
    scenarios:
      - ../scenarios/survey.yaml
      - ../scenarios/steady.yaml
  - name: CL0
    mode: absolute
    levels: {from: -0.15, to: 0.15, step: 0.03}
  - name: CLalpha
    mode: absolute
    levels: {from: -1, to: 4, step: 1}
  - name: CD0
    mode: absolute
    levels: {from: -0.010, to: 0.010, step: 0.002}
