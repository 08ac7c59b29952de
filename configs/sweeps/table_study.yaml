# An external design matrix (docs/sweeps.md, "Designs from other tools"): the 8 points of
# ../designs/table_points.csv, one column per factor, run with 4 seeds each in steady wind. The
# points were drawn with numpy (the command is in docs/sweeps.md); a design made with SALib,
# OpenTURNS or Dakota runs the same way once written as such a table. The analysis is the lhs one:
# summary.csv and regression.csv (SRC, PRCC).
# Run: aerosens sweep configs/sweeps/table_study.yaml -o out/table    (keys: docs/sweeps.md)
format_version: 1
name: table_study
description: an external design table over the CL0 and CD0 errors of the estimator's model
scenario: ../scenarios/steady.yaml
seed: 2024
replications: 4
estimators: [direct, ekf, ekf_amae]
design: {type: table, file: ../designs/table_points.csv}
factors:
  - {name: CL0, mode: absolute, range: [-0.15, 0.15]}
  - {name: CD0, mode: absolute, range: [-0.01, 0.01]}
