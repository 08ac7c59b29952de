#!/bin/sh
# The installed library as a consumer sees it (docs/library.md): `cmake --install` of this build
# into a temporary prefix, the installed tree checked (files, no path of the build or source tree),
# then examples/consumer configured and built against the prefix with find_package(aerosens) and
# the same compiler, and run on the installed steady scenario shortened to 20 s: every estimator's
# metrics finite, and its run JSON identical to the installed `aerosens run --json`.
# With PYTHON (the build has the Python module), the installed module must import from the prefix.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR WORK_DIR CMAKE CXX_COMPILER CMAKE_GENERATOR LIBDIR
#        [PYTHON]   (LIBDIR: the build's CMAKE_INSTALL_LIBDIR, "lib" unless configured otherwise)
set -eu
build=$1 src=$2 work=$3 cmake=$4 cxx=$5 generator=$6 libdir=$7 python=${8:-}
prefix=$work/prefix
fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$work" && mkdir -p "$work"
"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log" || fail "cmake --install failed"

package=$libdir/cmake/aerosens
for f in $package/aerosensConfig.cmake $package/aerosensConfigVersion.cmake \
         $package/aerosensTargets.cmake bin/aerosens \
         include/aerosens/core/estimation/ekf.h include/aerosens/core/evaluation/evaluate.h \
         include/aerosens/sweeps/engine.h include/aerosens/identification/fit.h \
         include/aerosens/reports/report.h include/aerosens/core/common/version_number.h \
         share/aerosens/configs/scenarios/steady.yaml \
         share/aerosens/configs/aircraft/skywalker_x8.yaml \
         share/doc/aerosens/README.md share/doc/aerosens/docs/library.md; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
for lib in core sweeps identification reports; do
  ls "$prefix/$libdir"/libaerosens_$lib.* >/dev/null 2>&1 \
    || fail "library aerosens_$lib not installed"
done
[ ! -e "$prefix/include/aerosens/apps" ] || fail "the program's own headers (apps/) were installed"
# No installed text file names the build tree or the source tree of this machine.
for tree in "$(cd "$build" && pwd -P)" "$(cd "$src" && pwd -P)"; do
  if grep -rIlF "$tree" "$prefix" >"$work/paths.txt"; then
    cat "$work/paths.txt" >&2
    fail "installed files name $tree"
  fi
done

if [ -n "$python" ]; then
  site=$(cd "$prefix" && ls -d "$libdir"/python3*/site-packages 2>/dev/null || true)
  [ -n "$site" ] || fail "no Python module installed under $libdir/python3*/site-packages"
  from=$(cd "$work" && PYTHONPATH="$prefix/$site" "$python" -c \
         'import aerosens; print(aerosens.__file__, aerosens.__version__)') \
    || fail "the installed Python module does not import"
  case $from in "$prefix/$site/"*) ;; *) fail "aerosens imported from elsewhere: $from" ;; esac
fi

# Configure and build the example against the prefix only.
"$cmake" -S "$src/examples/consumer" -B "$work/build" -G "$generator" \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/configure.log" 2>&1 \
  || { cat "$work/configure.log" >&2; fail "configuring examples/consumer failed"; }
grep -qE "aerosens [0-9]+\.[0-9]+\.[0-9]+ from $prefix/$package" "$work/configure.log" \
  || { cat "$work/configure.log" >&2; fail "aerosens was not found in the prefix"; }
"$cmake" --build "$work/build" >"$work/build.log" 2>&1 \
  || { cat "$work/build.log" >&2; fail "building examples/consumer failed"; }
consumer=$work/build/aerosens_consumer

# The installed configs, with a 20 s copy of the steady scenario for the installed program.
cp -R "$prefix/share/aerosens/configs" "$work/configs"
sed 's/^\(  duration_s:\) *90 /\1 20 /' "$work/configs/scenarios/steady.yaml" \
  >"$work/configs/scenarios/steady_20s.yaml"
grep -q '^  duration_s: 20 ' "$work/configs/scenarios/steady_20s.yaml" \
  || fail "could not shorten configs/scenarios/steady.yaml (its duration_s line changed?)"

status=0
"$consumer" "$work/configs/scenarios/steady.yaml" --duration 20 >"$work/metrics.txt" || status=$?
cat "$work/metrics.txt"
[ "$status" -eq 0 ] || fail "aerosens_consumer exited with $status"
number='-?[0-9]+\.[0-9]+'
for e in direct ekf ekf_amae ekf_offsets ekf_offsets_amae; do
  grep -Eq "^$e: status ok rmse_hspeed=$number rmse_hdir_deg=$number rmse_vertical=$number \
rmse_wind_vector=$number\$" "$work/metrics.txt" || fail "no finite metrics of $e"
done

# The library gives what the program gives: identical run JSON, but for the program's provenance
# block (which names the shortened copy of the scenario the program was given).
"$consumer" "$work/configs/scenarios/steady.yaml" --duration 20 --json >"$work/consumer.json"
"$prefix/bin/aerosens" run "$work/configs/scenarios/steady_20s.yaml" --json >"$work/run.json" \
  || fail "installed aerosens run failed"
grep -q '"provenance"' "$work/run.json" || fail "aerosens run --json has no provenance"
python3 - "$work/consumer.json" "$work/run.json" <<'PY' || fail "consumer and aerosens run --json differ"
import json, sys
consumer, run = (json.load(open(path)) for path in sys.argv[1:3])
run.pop("provenance")
sys.exit(0 if consumer == run else 1)
PY

# Bad input is refused with exit 2 and a message naming the file.
status=0
"$consumer" "$work/missing.yaml" 2>"$work/err.txt" || status=$?
[ "$status" -eq 2 ] || fail "a missing scenario gave exit $status, expected 2"
grep -qF "missing.yaml" "$work/err.txt" || fail "the error does not name the file"
echo "consumer_test: ok"
