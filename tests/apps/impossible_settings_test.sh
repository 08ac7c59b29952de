#!/bin/sh
# Impossible study settings (issue 12): a settling time at or beyond the flight's duration is
# refused with exit 2 naming the file, line and key (sweep) or the option (run), instead of every
# run ending no_data with exit 0; a sweep in which every row failed exits 1 with the reasons.
# Usage: impossible_settings_test.sh AEROSENS_BINARY SOURCE_DIR WORK_DIR
. "$(dirname "$0")/common.sh"
study() {  # study FILE SCENARIO LINE5 MORE...: line 5 is LINE5 (settling_time_s when given)
  file=$1
  shift
  {
    printf 'format_version: 1\nname: s\nscenario: %s\nestimators: [direct]\n' "$1"
    shift
    for line in "$@"; do printf '%s\n' "$line"; done
  } > "$file"
}

sed 's/^  enabled: true                 # baseline only/  enabled: false # baseline only/' \
  "$src/configs/sensors/low_cost.yaml" > "$work/no_vanes.yaml"
grep -q '^  enabled: false # baseline only' "$work/no_vanes.yaml" ||
  fail "no_vanes.yaml: sed missed"
scenario() {  # scenario FILE SENSORS DURATION
  cat > "$1" <<YAML
format_version: 1
name: short
aircraft: $src/configs/aircraft/study_flying_wing.yaml
sensors: $2
sim: {duration_s: $3, dt_s: 0.001}
wind:
  profile: {type: steady, wind_ned_m_s: [5, 5, -1]}
YAML
}
scenario "$work/six.yaml" "$src/configs/sensors/low_cost.yaml" 6
scenario "$work/no_vanes_six.yaml" no_vanes.yaml 6
beyond="is not less than the flight's duration"

study "$work/at_end.yaml" six.yaml "settling_time_s: 6" "design: {type: oat}"
expect sweep_at_end 2 \
  "$work/at_end.yaml:5: key 'settling_time_s': 6 s $beyond (sim.duration_s = 6 s in $work/six" \
  sweep "$work/at_end.yaml" -o "$work/o_at_end"
[ ! -e "$work/o_at_end" ] || fail "sweep_at_end: an output directory was made"
# Not given: the default of 10 s, beyond the 6 s flight.
study "$work/default.yaml" six.yaml "design: {type: oat}"
expect sweep_default 2 "$work/default.yaml: key 'settling_time_s': 10 s (the default) $beyond" \
  sweep "$work/default.yaml" -o "$work/o_default"
# A factor that shortens the flight below the settling time: refused at the nominal point.
study "$work/factor.yaml" six.yaml "settling_time_s: 3" "design: {type: oat}" "factors:" \
  "  - {name: d, target: scenario.sim.duration_s, mode: value, nominal: 2, levels: [6]}"
expect sweep_factor 2 \
  "$work/factor.yaml:5: key 'settling_time_s': 3 s $beyond (sim.duration_s = 2 s" \
  sweep "$work/factor.yaml" -o "$work/o_factor"
# run --settling-time
expect run_at_end 2 \
  "--settling-time 7 s $beyond (sim.duration_s = 6 s in $work/six.yaml)" \
  run "$work/six.yaml" --settling-time 7 -o "$work/o_run"
[ ! -e "$work/o_run" ] || fail "run: output written"

# Every row fails (the direct calculation needs vanes): exit 1, the summary printed, the reason.
study "$work/all_fail.yaml" no_vanes_six.yaml "settling_time_s: 2" "design: {type: oat}"
expect all_fail 1 "every one of the 1 rows (1 runs) failed" \
  sweep "$work/all_fail.yaml" -o "$work/o_all_fail" --threads 1
grep -q "1 rows: unavailable: " "$work/all_fail.err" ||
  fail "all_fail: no reason: $(cat "$work/all_fail.err")"
grep -q "^runs  *1 total" "$work/all_fail.out" ||
  fail "all_fail: no summary: $(cat "$work/all_fail.out")"
# One that succeeds exits 0.
study "$work/ok.yaml" six.yaml "settling_time_s: 2" "design: {type: oat}"
expect ok 0 "" sweep "$work/ok.yaml" -o "$work/o_ok" --threads 1
echo "ok"
