# The shared start of the command-line tests, sourced first by each (`. "$(dirname "$0")/common.sh"`)
# with the test's own arguments: AEROSENS_BINARY SOURCE_DIR WORK_DIR. Sets bin, src and work (made
# fresh and empty) and defines fail, expect, short_scenario and without_wall_ms.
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
expect() {  # expect NAME CODE TEXT ARGS...: `aerosens ARGS...` exits CODE with TEXT in stderr
  name=$1
  code=$2
  text=$3
  shift 3
  "$bin" "$@" > "$work/$name.out" 2> "$work/$name.err"
  rc=$?
  [ $rc -eq "$code" ] || fail "$name: exit $rc, expected $code: $(cat "$work/$name.err")"
  grep -qF -- "$text" "$work/$name.err" ||
    fail "$name: expected '$text' in: $(cat "$work/$name.err")"
}
short_scenario() {  # short_scenario FILE: a 4 s steady flight of the shipped aircraft and sensors
  cat > "$1" <<YAML
format_version: 1
name: short
aircraft: $src/configs/aircraft/study_flying_wing.yaml
sensors: $src/configs/sensors/low_cost.yaml
sim: {duration_s: 4, dt_s: 0.001}
wind:
  profile: {type: steady, wind_ned_m_s: [5, 5, -1]}
YAML
}
without_wall_ms() {  # without_wall_ms RESULTS_CSV: the file without its wall_ms column
  awk 'function split_csv(line, f,   n, i, c, quoted, cell) {  # commas inside quotes are text
         n = 0; cell = ""; quoted = 0
         for (i = 1; i <= length(line); i++) {
           c = substr(line, i, 1)
           if (c == "\"") quoted = !quoted
           if (c == "," && !quoted) { f[++n] = cell; cell = "" } else cell = cell c
         }
         f[++n] = cell
         return n
       }
       { n = split_csv($0, f); out = "" }
       NR == 1 { for (i = 1; i <= n; i++) if (f[i] == "wall_ms") w = i }
       { for (i = 1; i <= n; i++) if (i != w) out = out f[i] ","; print out }' "$1"
}
