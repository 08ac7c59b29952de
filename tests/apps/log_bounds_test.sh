#!/bin/sh
# A flight log whose airspeed column holds 1e308 is refused (issue 12), naming the line and the
# column, exit 2, instead of being estimated (the EKF diverged, the direct calculation printed a
# 300-digit mean wind). `fit` reads it as nan and skips it (tests/identification covers that).
# Usage: log_bounds_test.sh AEROSENS_BINARY SOURCE_DIR WORK_DIR
. "$(dirname "$0")/common.sh"
cat > "$work/scenario.yaml" <<YAML
format_version: 1
name: short
aircraft: $src/configs/aircraft/study_flying_wing.yaml
sensors: $src/configs/sensors/low_cost.yaml
sim: {duration_s: 3, dt_s: 0.001}
wind:
  profile: {type: steady, wind_ned_m_s: [5, 5, -1]}
YAML
"$bin" simulate "$work/scenario.yaml" -o "$work/log.csv" > /dev/null 2> "$work/sim.err" ||
  fail "simulate: $(cat "$work/sim.err")"
"$bin" estimate "$work/log.csv" --min-segment 0 > /dev/null 2> "$work/ok.err" ||
  fail "estimate: $(cat "$work/ok.err")"
# The tas_m_s column and the first data line whose cell there is filled.
col=$(grep -v '^#' "$work/log.csv" | head -1 | tr ',' '\n' | grep -n '^tas_m_s$' | cut -d: -f1)
[ -n "$col" ] || fail "no tas_m_s column"
line=$(awk -F, -v c="$col" '!/^#/ && ++n > 1 && $c != "" { print NR; exit }' "$work/log.csv")
[ -n "$line" ] || fail "no airspeed sample"
awk -F, -v OFS=, -v c="$col" -v l="$line" 'NR == l { $c = "1e308" } { print }' "$work/log.csv" \
  > "$work/bad.csv"
"$bin" estimate "$work/bad.csv" > "$work/bad.out" 2> "$work/bad.err"
rc=$?
[ $rc -eq 2 ] || fail "estimate: exit $rc, expected 2: $(cat "$work/bad.err")"
grep -qF "$work/bad.csv:$line: column 'tas_m_s': value 1e308 is outside the physical bounds" \
  "$work/bad.err" || fail "estimate: message: $(cat "$work/bad.err")"
[ -s "$work/bad.out" ] && fail "estimate: printed estimates: $(head -3 "$work/bad.out")"
echo "ok"
