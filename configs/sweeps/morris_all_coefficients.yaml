# Morris screening of every aerodynamic coefficient of the estimator's model (the 27 of the linear
# form of docs/method.md §2 that configs/aircraft/study_flying_wing.yaml uses), each with a relative error of
# -20 % to +20 % in the estimator's copy only (the truth flies the nominal model), in steady wind.
# Morris (1991) elementary effects on r = 10 trajectories of p = 4 levels (Delta = 2/3 of the range),
# 2 seeds per point: 10 x 28 = 280 points, 560 runs. morris.csv ranks the coefficients by mu* (mean
# absolute effect, Campolongo et al. 2007) per metric; sigma flags nonlinearity and interactions.
# A coefficient whose nominal value is 0 (CDalpha2, and any zero lateral term) cannot move under a
# relative error and comes out inert by construction.
# Run: aerosens sweep configs/sweeps/morris_all_coefficients.yaml -o out/morris    (keys: docs/sweeps.md)
format_version: 1
name: morris_all_coefficients
description: Morris screening, all 27 aerodynamic coefficients of the estimator model, relative error +-20 %
seed: 1991
scenario: ../scenarios/steady.yaml
replications: 2
settling_time_s: 10
design:
  type: morris
  trajectories: 10
  levels: 4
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
