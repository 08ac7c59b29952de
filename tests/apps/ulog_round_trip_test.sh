# The PX4 path end to end: one simulated flight written as the flight-log CSV and as a PX4 ULog file
# (`aerosens simulate -o FLIGHT.ulg`), then `aerosens estimate` and `aerosens fit --log` on both.
# The ULog differs from the CSV only by float32 rounding (relative 6e-8; every sample is logged), so:
#   - the EKF wind RMSE against the truth wind (steady (5, 5, -1) m/s, no turbulence) agrees within
#     2 % (+ 1 mm/s) between the two;
#   - every fitted coefficient agrees within 0.1 of its standard error.
# Both bounds are far above the float32 effect and far below what a wrong unit, frame, sign or rate
# in the conversion produces. Also: `log info` reads the file, and `log convert` of a ULog without
# the airspeed topics (none here) is covered by flight_log_ulog_test.
. "$(dirname "$0")/common.sh"

cat > "$work/flight.yaml" <<YAML
format_version: 1
name: round_trip
aircraft: $src/configs/aircraft/study_flying_wing.yaml
sensors: $src/configs/sensors/low_cost.yaml
sim: {duration_s: 30, dt_s: 0.001, airspeed_m_s: 16.8, altitude_m: 50}
wind:
  profile: {type: steady, wind_ned_m_s: [5, 5, -1]}
  turbulence: {enabled: false}
maneuvers:
  - {type: 3211, start_s: 2, channel: elevator, amplitude_deg: 12, pulse_width_s: 0.4}
  - {type: doublet, start_s: 6, channel: aileron, amplitude_deg: 8, pulse_width_s: 0.5}
  - {type: 3211, start_s: 8, channel: throttle, amplitude: 0.4, pulse_width_s: 1.0}
  - {type: orbit, start_s: 14, duration_s: 16, rate_deg_s: 20}
  - {type: 3211, start_s: 18, channel: elevator, amplitude_deg: 12, pulse_width_s: 0.3}
  - {type: 3211, start_s: 24, channel: throttle, amplitude: 0.4, pulse_width_s: 0.8}
YAML
cat > "$work/fit.yaml" <<YAML
format_version: 1
log: {file: flight.csv}
prior: $src/configs/identification/prior_wrong.yaml
free: [CL0, CLalpha, CD0]
wind: {model: constant}
residuals: {specific_force: true, airspeed: true, vanes: auto, moments: false}
sigmas: {accel_m_s2: 0.1, airspeed_m_s: 1.0, vane_deg: 1.0}
reconstruction:
  enabled: true
  attitude_sigma_deg: 1.0
  gyro_sigma_deg_s: 0.5
  gnss_velocity_sigma_m_s: 0.3
  accel_sigma_m_s2: 0.1
validation: {fraction: 0.2}
output: {plots: false}
YAML

for f in csv ulg; do
  "$bin" simulate "$work/flight.yaml" -o "$work/flight.$f" > "$work/sim_$f.out" 2>&1 ||
    fail "simulate -o flight.$f: $(cat "$work/sim_$f.out")"
done
head -c 4 "$work/flight.ulg" | grep -q ULog || fail "flight.ulg does not start with the ULog magic"
grep -q "PX4 v1.14 ULog" "$work/sim_ulg.out" || fail "simulate did not say it wrote ULog"
"$bin" simulate "$work/flight.yaml" --format ulog -o "$work/forced.log" > /dev/null 2>&1 ||
  fail "simulate --format ulog"
head -c 4 "$work/forced.log" | grep -q ULog || fail "--format ulog did not write ULog"

"$bin" log info "$work/flight.ulg" > "$work/info.out" 2>&1 || fail "log info: $(cat "$work/info.out")"
for topic in sensor_combined vehicle_attitude vehicle_gps_position airspeed_validated \
  actuator_servos vehicle_status vehicle_land_detected aerosens_truth; do
  grep -q "^  $topic " "$work/info.out" || fail "log info does not list $topic"
done

# EKF wind RMSE against the steady truth wind, after the first 5 s.
rmse() {
  awk -F, '/^#/ { next }
    !h { for (i = 1; i <= NF; ++i) c[$i] = i; h = 1; next }
    $c["t_s"] >= 5 { n++; s += ($c["ekf_wn_m_s"] - 5)^2 + ($c["ekf_we_m_s"] - 5)^2 + ($c["ekf_wd_m_s"] + 1)^2 }
    END { if (n == 0) print "nan"; else printf "%.6f\n", sqrt(s / n) }' "$1"
}
for f in csv ulg; do
  "$bin" estimate "$work/flight.$f" -o "$work/est_$f.csv" > "$work/est_$f.out" 2>&1 ||
    fail "estimate flight.$f: $(cat "$work/est_$f.out")"
done
r_csv=$(rmse "$work/est_csv.csv")
r_ulg=$(rmse "$work/est_ulg.csv")
awk -v a="$r_csv" -v b="$r_ulg" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a > 0 && d <= 0.02 * a + 0.001) }' ||
  fail "EKF wind RMSE: CSV $r_csv m/s, ULog $r_ulg m/s (tolerance 2 % + 1 mm/s)"
echo "EKF wind RMSE: CSV $r_csv m/s, ULog $r_ulg m/s"

# The 30 s flight is too short for CL0 to be separated from the vertical wind (the fit flags it and
# would write no file): what is compared here is the two paths, so the file is written anyway.
for f in csv ulg; do
  (cd "$work" && "$bin" fit fit.yaml --log "flight.$f" -q -o "fitted_$f.yaml" --report-dir "rep_$f" \
    --allow-unidentified) \
    > "$work/fit_$f.out" 2>&1 || fail "fit --log flight.$f: $(cat "$work/fit_$f.out")"
done
for q in CL0 CLalpha CD0; do
  c=$(awk -v q=$q '$1 == q && NF >= 5 { print $4, $5; exit }' "$work/fit_csv.out")
  u=$(awk -v q=$q '$1 == q && NF >= 5 { print $4; exit }' "$work/fit_ulg.out")
  [ -n "$c" ] && [ -n "$u" ] || fail "no $q row in the fit output: $(cat "$work/fit_ulg.out")"
  awk -v c="$c" -v u="$u" 'BEGIN { split(c, a, " "); d = a[1] - u; if (d < 0) d = -d; exit !(a[2] > 0 && d <= 0.1 * a[2]) }' ||
    fail "$q: CSV fit $c (estimate, std.error), ULog fit $u: differ by more than 0.1 std.error"
  echo "$q: CSV (estimate, se) $c, ULog $u"
done
echo "PASS"
