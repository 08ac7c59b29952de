#!/bin/sh
# Errors in the configs a sweep reads name the file and line of the bad value (issue 12): the
# scenario's, the aircraft's and the estimator's own, as `run` reports them, also for a value a
# factor set; and a refused --resume names the included file that changed, not the scenario.
# Usage: sweep_config_lines_test.sh AEROSENS_BINARY SOURCE_DIR WORK_DIR
. "$(dirname "$0")/common.sh"

# Line numbers below are those of these files as written here (or found in them with grep).
sed 's/^mass_kg: 4.00 /mass_kg: -4.0 /' "$src/configs/aircraft/study_flying_wing.yaml" \
  > "$work/bad_aircraft.yaml"
mass_line=$(grep -n '^mass_kg: -4.0' "$work/bad_aircraft.yaml" | cut -d: -f1)
[ -n "$mass_line" ] || fail "aircraft copy: no mass_kg line"
cp "$src/configs/aircraft/study_flying_wing.yaml" "$work/aircraft.yaml"
cp "$src/configs/sensors/low_cost.yaml" "$work/sensors.yaml"
printf 'format_version: 1\nname: est\nekf:\n  measurement_noise:\n    gnss_vn_m_s: -0.3\n' \
  > "$work/bad_est.yaml"

scenario() {  # scenario FILE AIRCRAFT DURATION: line 8 holds duration_s
  cat > "$1" <<YAML
# a short steady flight
format_version: 1
name: short
aircraft: $2
sensors: sensors.yaml

sim:
  duration_s: $3
  dt_s: 0.001
wind:
  profile: {type: steady, wind_ned_m_s: [5, 5, -1]}
YAML
}
study() {  # study FILE SCENARIO EXTRA...
  file=$1
  sc=$2
  shift 2
  {
    printf 'format_version: 1\nname: lines\nseed: 1\nscenario: %s\nsettling_time_s: 2\n' "$sc"
    printf 'estimators: [direct]\n'
    for line in "$@"; do printf '%s\n' "$line"; done
    printf 'design: {type: oat}\n'
  } > "$file"
}

scenario "$work/bad_duration.yaml" aircraft.yaml -1
study "$work/s1.yaml" bad_duration.yaml
expect scenario_line 2 "$work/bad_duration.yaml:8: key 'sim.duration_s'" \
  sweep "$work/s1.yaml" -o "$work/o1"
# The same file through `run` gives the same place.
expect run_line 2 "$work/bad_duration.yaml:8: key 'sim.duration_s'" run "$work/bad_duration.yaml"

scenario "$work/bad_mass.yaml" bad_aircraft.yaml 6
study "$work/s2.yaml" bad_mass.yaml
expect aircraft_line 2 "$work/bad_aircraft.yaml:$mass_line: key 'mass_kg'" sweep "$work/s2.yaml" -o "$work/o2"

scenario "$work/good.yaml" aircraft.yaml 6
study "$work/s3.yaml" good.yaml "estimator: bad_est.yaml"
expect estimator_line 2 "$work/bad_est.yaml:5: key 'ekf.measurement_noise.gnss_vn_m_s'" \
  sweep "$work/s3.yaml" -o "$work/o3"

# A factor that sets a value keeps the value's line: the nominal point's check reports it.
study "$work/s4.yaml" good.yaml
{
  printf 'factors:\n'
  printf '  - {name: d, target: scenario.sim.duration_s, mode: value, nominal: -2, levels: [6]}\n'
} >> "$work/s4.yaml"
expect factor_line 2 "$work/good.yaml:8: key 'sim.duration_s': value -2 must be > 0" \
  sweep "$work/s4.yaml" -o "$work/o4"

# Resume after the aircraft file changed: refused, naming the aircraft file.
study "$work/s5.yaml" good.yaml
"$bin" sweep "$work/s5.yaml" -o "$work/o5" --threads 1 > "$work/s5.out" 2> "$work/s5.err" ||
  fail "s5: $(cat "$work/s5.err")"
sed -i 's/^mass_kg: 4.00 /mass_kg: 4.10 /' "$work/aircraft.yaml"
expect resume_names_aircraft 2 "its config aircraft:aircraft.yaml is" \
  sweep "$work/s5.yaml" -o "$work/o5" --resume
grep -q "scenario:" "$work/resume_names_aircraft.err" &&
  fail "resume: the message names the scenario: $(cat "$work/resume_names_aircraft.err")"
echo "ok"
