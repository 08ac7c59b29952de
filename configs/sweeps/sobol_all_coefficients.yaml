# Variance-based (Sobol) sensitivity of the wind estimates to every aerodynamic coefficient of the
# estimator's model (the 27 of configs/aircraft/study_flying_wing.yaml), each with a relative error of
# -20 % to +20 % in the estimator's copy only, in steady wind. Saltelli scheme with N = 345 base rows:
# N (d + 2) = 345 x 29 = 10,005 points, one seed each (common random numbers: one simulated flight
# for the whole study, so every run is the estimators alone). It is the large study of the benchmark
# BM_SobolStudy (docs/performance.md, "Large studies"): about 10,000 runs, for throughput and memory.
# With 27 factors and N = 345 the S1 intervals stay wide; for the ranking use Morris first
# (morris_all_coefficients.yaml), then Sobol on the few factors that matter (sobol_lift_drag.yaml).
# A coefficient whose nominal value is 0 cannot move under a relative error (inert by construction).
# Run: aerosens sweep configs/sweeps/sobol_all_coefficients.yaml -o out/sobol_all   (keys: docs/sweeps.md)
format_version: 1
name: sobol_all_coefficients
description: Sobol indices, all 27 aerodynamic coefficients of the estimator model, relative error +-20 %
seed: 2010
scenario: ../scenarios/steady.yaml
replications: 1
settling_time_s: 10
estimators: [direct, ekf, ekf_amae]
design:
  type: sobol
  base_samples: 345
  base: sobol
analysis:
  bootstrap: 1000
  confidence: 0.95
factors:
  - {name: CL0, mode: relative, range: [-0.2, 0.2]}
  - {name: CLalpha, mode: relative, range: [-0.2, 0.2]}
  - {name: CLq, mode: relative, range: [-0.2, 0.2]}
  - {name: CLde, mode: relative, range: [-0.2, 0.2]}
  - {name: CD0, mode: relative, range: [-0.2, 0.2]}
  - {name: CDalpha, mode: relative, range: [-0.2, 0.2]}
  - {name: CDalpha2, mode: relative, range: [-0.2, 0.2]}
  - {name: CDde, mode: relative, range: [-0.2, 0.2]}
  - {name: CY0, mode: relative, range: [-0.2, 0.2]}
  - {name: CYbeta, mode: relative, range: [-0.2, 0.2]}
  - {name: CYp, mode: relative, range: [-0.2, 0.2]}
  - {name: CYr, mode: relative, range: [-0.2, 0.2]}
  - {name: CYda, mode: relative, range: [-0.2, 0.2]}
  - {name: Cl0, mode: relative, range: [-0.2, 0.2]}
  - {name: Clbeta, mode: relative, range: [-0.2, 0.2]}
  - {name: Clp, mode: relative, range: [-0.2, 0.2]}
  - {name: Clr, mode: relative, range: [-0.2, 0.2]}
  - {name: Clda, mode: relative, range: [-0.2, 0.2]}
  - {name: Cm0, mode: relative, range: [-0.2, 0.2]}
  - {name: Cmalpha, mode: relative, range: [-0.2, 0.2]}
  - {name: Cmq, mode: relative, range: [-0.2, 0.2]}
  - {name: Cmde, mode: relative, range: [-0.2, 0.2]}
  - {name: Cn0, mode: relative, range: [-0.2, 0.2]}
  - {name: Cnbeta, mode: relative, range: [-0.2, 0.2]}
  - {name: Cnp, mode: relative, range: [-0.2, 0.2]}
  - {name: Cnr, mode: relative, range: [-0.2, 0.2]}
  - {name: Cnda, mode: relative, range: [-0.2, 0.2]}
