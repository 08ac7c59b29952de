# The golden study: a small fixed-seed study whose results.csv (without wall_ms) is checked in as
# results.golden.csv and compared value for value by tests/sweeps/golden_study_test.cc. Any change of
# the numbers the simulator, the estimators or the metrics produce shows up there; a deliberate change
# regenerates the file in the same commit (AEROSENS_UPDATE_GOLDEN=1, see the test) and says why.
# One-at-a-time: nominal (steady, no model error), the sinusoidal scenario, CL0 -0.06 and +0.06,
# CD0 +0.004, and a doubled accelerometer noise (a truth-side factor: its own simulated flights).
# 6 points x 2 seeds = 12 runs of every estimator.
format_version: 1
name: golden
seed: 7
replications: 2
settling_time_s: 5
design:
  type: oat
factors:
  - name: scenario
    scenarios: [steady_short.yaml, sinusoidal_short.yaml]
  - name: CL0
    mode: absolute
    levels: [-0.06, 0.06]
  - name: CD0
    mode: absolute
    levels: [0.004]
  - name: accel_noise
    target: scenario.sensors.ins.accel_noise_m_s2
    mode: relative
    levels: [1]
