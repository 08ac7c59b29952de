#!/bin/sh
# metrics.json of one run records where its numbers came from (issue 12): the applied --error
# values, the estimator aircraft and estimator config (path and the content hash study.json gives
# the same file), the settling time, the seed and the version.
# Usage: run_provenance_test.sh AEROSENS_BINARY SOURCE_DIR WORK_DIR
. "$(dirname "$0")/common.sh"
cp "$src/configs/estimators/default.yaml" "$work/est.yaml"
cp "$src/configs/aircraft/skywalker_x8.yaml" "$work/model.yaml"
short_scenario "$work/scenario.yaml"
"$bin" run "$work/scenario.yaml" --estimator "$work/est.yaml" --estimator-aircraft \
  "$work/model.yaml" --error CL0=+0.05 --error CD0=-10% --settling-time 1.5 --seed 7 \
  -o "$work/run" > /dev/null 2> "$work/run.err" || fail "run: $(cat "$work/run.err")"
m="$work/run/metrics.json"
block() {  # block NAME: the lines of the object "NAME": { ... } (without nested objects)
  sed -n "/\"$1\": {/,/}/p" "$m"
}
provenance() {  # from "provenance": { to the end of the file
  sed -n '/"provenance": {/,$p' "$m"
}
has() {  # has TEXT LINES
  printf '%s\n' "$2" | grep -qF -- "$1" || fail "metrics.json: no '$1' in: $2"
}
has '"errors": ["CL0=+0.05", "CD0=-10%"]' "$(cat "$m")"
has '"settling_time_s": 1.5' "$(provenance)"
has '"seed": 7' "$(provenance)"
version=$("$bin" --version | sed 's/^aerosens \([^ ]*\) .*/\1/')
has "\"aerosens_version\": \"$version\"" "$(provenance)"
has "\"path\": \"$work/est.yaml\"" "$(block estimator_config)"
has '"source": "--estimator"' "$(block estimator_config)"
has "\"path\": \"$work/model.yaml\"" "$(block estimator_aircraft)"
has '"source": "--estimator-aircraft"' "$(block estimator_aircraft)"

# The hashes are those a sweep records for the same files.
cat > "$work/study.yaml" <<YAML
format_version: 1
name: p
scenario: scenario.yaml
estimator: est.yaml
estimator_aircraft: model.yaml
estimators: [direct]
settling_time_s: 1
design: {type: oat}
YAML
"$bin" sweep "$work/study.yaml" -o "$work/sweep" > /dev/null 2> "$work/sweep.err" ||
  fail "sweep: $(cat "$work/sweep.err")"
hash_of() {  # hash_of KEY: the value of "KEY": "<hash>" in study.json's config_hashes
  sed -n '/"config_hashes": {/,/}/p' "$work/sweep/study.json" | grep -F "\"$1\"" |
    sed 's/.*: "\([0-9a-f]*\)".*/\1/'
}
est_hash=$(hash_of "estimator:est.yaml")
model_hash=$(hash_of "estimator_aircraft:model.yaml")
[ -n "$est_hash" ] && [ -n "$model_hash" ] || fail "study.json: no config hashes"
has "\"hash\": \"$est_hash\"" "$(block estimator_config)"
has "\"hash\": \"$model_hash\"" "$(block estimator_aircraft)"

# --json prints the same provenance; without --estimator the defaults are named.
"$bin" run "$work/scenario.yaml" --settling-time 1 --json > "$work/run.json" 2> "$work/json.err" ||
  fail "run --json: $(cat "$work/json.err")"
m="$work/run.json"
has '"source": "built-in defaults"' "$(block estimator_config)"
has '"source": "truth aircraft"' "$(block estimator_aircraft)"
has "\"path\": \"$src/configs/aircraft/study_flying_wing.yaml\"" "$(block estimator_aircraft)"
has '"errors": []' "$(cat "$m")"
echo "ok"
