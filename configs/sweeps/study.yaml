# The study of docs/method.md §10 (Cheng et al.): the four wind scenarios of §5 flown with the nominal
# model, then the model-error study in the steady scenario, where the estimator's copy of one
# coefficient differs from the truth model's by a fixed error (the truth always flies the nominal model):
#   CL0      -0.15 to +0.15 in steps of 0.03
#   CLalpha  -1 to +4 in steps of 1 (per rad)
#   CD0      -0.010 to +0.010 in steps of 0.002
# 16 seeds (turbulence and sensor noise) per design point, the same 16 for every point (common random
# numbers), so the differences between error levels are the model error's effect, not noise.
# One-at-a-time design: the nominal point (steady, no error), each other scenario with the nominal
# model, and each coefficient through its levels with everything else nominal: 29 points, 464 runs.
# Run: aerosens sweep configs/sweeps/study.yaml -o out/study    (keys: docs/sweeps.md)
format_version: 1
name: cheng_model_error_study
description: docs/method.md §10 - four scenarios with the nominal model; CL0, CLalpha and CD0 errors in steady wind
seed: 2024
replications: 16
settling_time_s: 10          # s, metrics exclude the first 10 s of each 90 s flight (filter convergence)
# The estimators of the study. The EKF with coefficient-offset states (ekf_offsets, ekf_offsets_amae)
# is left out to keep this study, the main job of `make demo`, under 10 s on 2 cores; add it here to
# see it remove the model error, or run configs/sweeps/robust_study.yaml (docs/method.md 6.3).
estimators: [direct, ekf, ekf_amae]
design:
  type: oat
factors:
  - name: scenario           # categorical: the first entry is the nominal scenario
    scenarios:
      - ../scenarios/steady.yaml
      - ../scenarios/linear.yaml
      - ../scenarios/abrupt.yaml
      - ../scenarios/sinusoidal.yaml
  - name: CL0                # estimator model only, absolute error
    mode: absolute
    levels: {from: -0.15, to: 0.15, step: 0.03}
  - name: CLalpha            # per rad
    mode: absolute
    levels: {from: -1, to: 4, step: 1}
  - name: CD0
    mode: absolute
    levels: {from: -0.010, to: 0.010, step: 0.002}
