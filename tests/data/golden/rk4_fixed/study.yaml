# The golden study flown with the integrator before the multirate RK4 (sim.integrator: {method:
# rk4_fixed}, RK4 at 1 kHz; core/sim/integrator.h): the same design, seeds and scenarios as
# ../study.yaml. Its results.golden.csv is the golden file of that scheme as it was checked in before
# the multirate RK4 became the default, and tests/sweeps/golden_study_test.cc checks that this study
# still reproduces it bit for bit: the old scheme is still there, unchanged. It is never regenerated.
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
