#!/bin/sh
# Command-line behaviour of `aerosens fit` (docs/identification.md, "Bad input"): exit codes, messages
# and that no (partial) fitted file is written on bad input; then one small successful fit.
# Usage: cli_test.sh AEROSENS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "FAIL: $*"
  exit 1
}

# An unknown coefficient name: exit 2, the valid names listed, nothing written.
"$bin" fit "$src/configs/identification/refit_study.yaml" --free CL0,CLalfa -o "$work/unknown.yaml" 2> "$work/unknown.err"
rc=$?
[ $rc -eq 2 ] || fail "unknown coefficient: exit $rc, expected 2"
grep -q "unknown coefficient 'CLalfa' (did you mean 'CLalpha'?); valid names: CL0, CLalpha" \
  "$work/unknown.err" || fail "unknown coefficient: $(cat "$work/unknown.err")"
[ ! -e "$work/unknown.yaml" ] || fail "unknown coefficient: a fitted file was written"

# A prior that fails validation: exit 2 naming the file and key, nothing written.
sed -e 's/^mass_kg: .*/mass_kg: -4.0/' "$src/configs/identification/prior_wrong.yaml" > "$work/bad_prior.yaml"
"$bin" fit "$src/configs/identification/refit_study.yaml" --prior "$work/bad_prior.yaml" -o "$work/bad.yaml" 2> "$work/bad.err"
rc=$?
[ $rc -eq 2 ] || fail "bad prior: exit $rc, expected 2"
grep -q "bad_prior.yaml:[0-9]*: key 'mass_kg'" "$work/bad.err" || fail "bad prior: $(cat "$work/bad.err")"
[ ! -e "$work/bad.yaml" ] || fail "bad prior: a fitted file was written"

# A directory where the prior file is expected: exit 2 naming the key and line, not an internal error.
cat > "$work/dir_prior.yaml" <<YAML
format_version: 1
log: {simulate: {scenario: $src/configs/scenarios/identification.yaml}}
prior: $src/configs/aircraft
free: [CL0]
YAML
"$bin" fit "$work/dir_prior.yaml" -o "$work/dir_prior_out.yaml" 2> "$work/dir_prior.err"
rc=$?
[ $rc -eq 2 ] || fail "directory prior: exit $rc, expected 2: $(cat "$work/dir_prior.err")"
grep -q "dir_prior.yaml:3: key 'prior': '$src/configs/aircraft' is a directory" "$work/dir_prior.err" || fail "directory prior: $(cat "$work/dir_prior.err")"

# A log with a missing column: exit 2 naming the column.
cat > "$work/missing.csv" <<'CSV'
# aerosens flight log
# format_version: 1
# density_kg_m3: 1.2
t_s,ins_p_rad_s,ins_q_rad_s,ins_r_rad_s,ins_psi_rad,ins_theta_rad,ins_phi_rad,ins_ax_m_s2,ins_ay_m_s2,ins_az_m_s2,gnss_vn_m_s,gnss_ve_m_s,tas_m_s,ctrl_delta_a_rad,ctrl_delta_e_rad,ctrl_delta_p
0,0,0,0,0,0.05,0,0.1,0,-9.8,16,0,16.8,0,0.1,0.2
CSV
"$bin" fit --log "$work/missing.csv" --prior "$src/configs/identification/prior_wrong.yaml" --free CL0 -o "$work/missing.yaml" 2> "$work/missing.err"
rc=$?
[ $rc -eq 2 ] || fail "missing column: exit $rc, expected 2"
grep -q "gnss_vd_m_s" "$work/missing.err" || fail "missing column: $(cat "$work/missing.err")"
[ ! -e "$work/missing.yaml" ] || fail "missing column: a fitted file was written"

# Nothing to fit, no log: exit 2.
"$bin" fit --prior "$src/configs/identification/prior_wrong.yaml" --free CL0 2> "$work/nolog.err"
rc=$?
[ $rc -eq 2 ] || fail "no log: exit $rc, expected 2"

# A small successful fit: 40 s with elevator and throttle inputs and a turn
# (tests/data/short_identification.yaml).
cat > "$work/fit.yaml" <<YAML
format_version: 1
log: {simulate: {scenario: $src/tests/data/short_identification.yaml, seed: 3}}
prior: $src/configs/identification/prior_wrong.yaml
free: [CL0, CLalpha, CD0]
wind: {model: piecewise_linear, segment_s: 0.2, random_walk_m_s_per_sqrt_s: 0.1}
output: {fitted: fitted_default.yaml, plots: false}
YAML
"$bin" fit "$work/fit.yaml" -o "$work/out/FITTED.yaml" -q > "$work/ok.out" 2> "$work/ok.err"
rc=$?
[ $rc -eq 0 ] || fail "small fit: exit $rc: $(cat "$work/ok.err")"
[ -s "$work/out/FITTED.yaml" ] || fail "small fit: no FITTED.yaml"
[ -s "$work/out/fit_report.md" ] || fail "small fit: no fit_report.md"
grep -q "^name: study_flying_wing_prior_wrong_fitted" "$work/out/FITTED.yaml" || fail "small fit: fitted name"
grep -q "^CLalpha " "$work/ok.out" || fail "small fit: no estimate table"
grep -q "## Correlation matrix" "$work/out/fit_report.md" || fail "small fit: report without correlation matrix"
# The fitted file is a valid prior for another fit (same schema as configs/aircraft).
"$bin" fit "$work/fit.yaml" --prior "$work/out/FITTED.yaml" -o "$work/out2/FITTED.yaml" -q > /dev/null 2> "$work/ok2.err"
rc=$?
[ $rc -eq 0 ] || fail "refit from the fitted file: exit $rc: $(cat "$work/ok2.err")"
echo "cli_test: all checks passed"
