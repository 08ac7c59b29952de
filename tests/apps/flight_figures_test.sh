#!/bin/sh
# The wind over time (docs/reports.md, "Figures of one flight"): `aerosens run -o DIR` draws
# DIR/figures/wind and air_data (SVG and PNG) and `aerosens plot` the same for any estimates CSV; what
# the figures draw (their gnuplot data files) is the estimates CSV and the log's truth, value for
# value.
# Usage: flight_figures_test.sh AEROSENS_BINARY SOURCE_DIR WORK_DIR
. "$(dirname "$0")/common.sh"

# columns CSV NAME...: the named columns of an aerosens CSV (comment lines skipped), tab-separated,
# only the rows where the first named column is filled.
columns() {
  file=$1
  shift
  grep -v '^#' "$file" | awk -F, -v names="$*" '
    NR == 1 { n = split(names, want, " "); for (i = 1; i <= NF; i++) idx[$i] = i
              for (k = 1; k <= n; k++) if (!(want[k] in idx)) { print "no column " want[k]; exit 1 }
              next }
    $(idx[want[2]]) == "" { next }
    { line = ""; for (k = 1; k <= n; k++) line = line (k > 1 ? "\t" : "") $(idx[want[k]]); print line }'
}
# succeed NAME ARGS...: `aerosens ARGS...` exits 0 (stdout in $work/NAME.out).
succeed() {
  name=$1
  shift
  "$bin" "$@" > "$work/$name.out" 2> "$work/$name.err" ||
    fail "$name: exit $?: $(cat "$work/$name.err")"
}
# data FILE: a gnuplot data file without its comment lines.
data() { grep -v '^#' "$1"; }
valid_figure() {  # valid_figure STEM: STEM.svg is SVG text, STEM.png starts with the PNG signature
  grep -q '<svg' "$1.svg" || fail "$1.svg is not an SVG"
  [ "$(head -c 4 "$1.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$1.png is not a PNG"
}

short_scenario "$work/scenario.yaml"
succeed run run "$work/scenario.yaml" --settling-time 1 -o "$work/run"
fig=$work/run/figures
for stem in wind air_data; do valid_figure "$fig/$stem"; done
grep -q "figures" "$work/run.out" || fail "run: the figures are not named: $(cat "$work/run.out")"
est=$work/run/estimates.csv
for e in ekf ekf_amae direct ekf_offsets ekf_offsets_amae; do
  columns "$est" t_s ${e}_wn_m_s ${e}_we_m_s ${e}_wd_m_s > "$work/want_$e.tsv" || fail "$e: columns"
  [ -s "$work/want_$e.tsv" ] || fail "$e: no estimate in $est"
  data "$fig/wind_$e.dat" > "$work/got_$e.tsv"
  cmp -s "$work/want_$e.tsv" "$work/got_$e.tsv" || fail "wind_$e.dat differs from $est"
  columns "$est" t_s ${e}_alpha_rad ${e}_beta_rad > "$work/want_ab_$e.tsv"
  data "$fig/air_data_$e.dat" > "$work/got_ab_$e.tsv"
  cmp -s "$work/want_ab_$e.tsv" "$work/got_ab_$e.tsv" || fail "air_data_$e.dat differs from $est"
done
# The truth: total wind and profile, alpha and beta, from the log.
columns "$work/run/log.csv" t_s true_wn_m_s true_we_m_s true_wd_m_s true_wn_profile_m_s \
  true_we_profile_m_s true_wd_profile_m_s > "$work/want_truth.tsv"
[ -s "$work/want_truth.tsv" ] || fail "no truth in the log"
data "$fig/wind_truth.dat" > "$work/got_truth.tsv"
cmp -s "$work/want_truth.tsv" "$work/got_truth.tsv" || fail "wind_truth.dat differs from log.csv"
columns "$work/run/log.csv" t_s true_alpha_rad true_beta_rad > "$work/want_truth_ab.tsv"
data "$fig/air_data_truth.dat" > "$work/got_truth_ab.tsv"
cmp -s "$work/want_truth_ab.tsv" "$work/got_truth_ab.tsv" || fail "air_data_truth.dat differs"
# The scripts draw the truth (total and profile) and every estimator.
for t in "title 'true (total)'" "title 'true (profile)'" "'wind_truth.dat'" "'wind_ekf.dat'" \
  "'wind_ekf_amae.dat'" "'wind_ekf_offsets_amae.dat'"; do
  grep -qF "$t" "$fig/wind.gp" || fail "wind.gp does not draw $t"
done
# The EKF's wind sigma columns (ekf_sigma_wn_m_s, ...) are not an estimator.
[ ! -e "$fig/wind_ekf_sigma.dat" ] || fail "the EKF's sigma was drawn as an estimator"

# aerosens plot: the same figures from the files, with and without the log.
succeed plot plot "$est" --log "$work/run/log.csv" -o "$work/plot"
for stem in wind air_data; do
  valid_figure "$work/plot/$stem"
  cmp -s "$work/plot/$stem.gp" "$fig/$stem.gp" || fail "plot: $stem.gp differs from run -o's"
done
cmp -s "$work/plot/wind_ekf.dat" "$fig/wind_ekf.dat" || fail "plot: wind_ekf.dat differs"
succeed plot_nolog plot "$est" -o "$work/plot_nolog"
valid_figure "$work/plot_nolog/wind"
[ ! -e "$work/plot_nolog/wind_truth.dat" ] || fail "plot without --log drew a truth"
grep -q "no truth" "$work/plot_nolog.out" || fail "plot without --log: no note"

# An estimator whose status is unavailable (the direct calculation without vanes) is not drawn.
sed -e 's/^# direct_status: ok$/# direct_status: unavailable/' "$est" > "$work/no_direct.csv"
grep -q '^# direct_status: unavailable$' "$work/no_direct.csv" || fail "no direct_status line"
succeed plot_no_direct plot "$work/no_direct.csv" -o "$work/plot_no_direct"
[ -e "$work/plot_no_direct/wind_ekf.dat" ] || fail "plot_no_direct: no ekf"
[ ! -e "$work/plot_no_direct/wind_direct.dat" ] || fail "an unavailable estimator was drawn"

# Bad input: exit 2 naming the file and line; nothing drawn.
printf '# aerosens estimates\nt_s,foo\n0,1\n' > "$work/bad.csv"
expect plot_bad 2 "bad.csv:2: no estimator's wind columns" plot "$work/bad.csv" -o "$work/plot_bad"
[ ! -e "$work/plot_bad" ] || fail "plot_bad: a directory was made"
row=$(($(grep -n -m1 '^t_s,' "$est" | cut -d: -f1) + 1))  # the first data row
sed -e "${row}s/^\([^,]*\),[^,]*,/\1,oops,/" "$est" > "$work/bad_cell.csv"
expect plot_cell 2 "bad_cell.csv:$row: column 'ekf_wn_m_s': expected a number, got 'oops'" \
  plot "$work/bad_cell.csv" -o "$work/plot_cell"
succeed plot_help plot --help
grep -q -- "--log" "$work/plot_help.out" || fail "plot --help: no --log"
# --no-figures leaves them out.
succeed run_nofig run "$work/scenario.yaml" --settling-time 1 -o "$work/run_nofig" --no-figures
[ ! -e "$work/run_nofig/figures" ] || fail "--no-figures drew figures"
echo "ok"
