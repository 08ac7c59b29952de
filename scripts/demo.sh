#!/usr/bin/env bash
# `make demo`: the main job on the shipped configs. Runs the study of docs/method.md §10
# (configs/sweeps/study.yaml: four scenarios, CL0/CLalpha/CD0 error levels, 16 seeds) and its report.
# Usage: scripts/demo.sh AEROSENS_BINARY OUTPUT_DIR
set -euo pipefail
aerosens=$1
out=$2
mkdir -p "$out"
study_dir="$out/study"
resume=()
# A previous demo run of the same study is continued (or found complete) instead of refused.
[ -f "$study_dir/study.json" ] && resume=(--resume)
"$aerosens" sweep configs/sweeps/study.yaml -o "$study_dir" --threads "${THREADS:-2}" "${resume[@]}"
"$aerosens" report "$study_dir" -o "$out/report"
echo "demo: study results in $study_dir, report in $out/report/report.md"
