#!/bin/sh
# What the Makefile's commands build (make -n: printed, not run): `make demo` and `make install`
# build only the aerosens program (and the libraries it links; install also the Python module when
# it is configured), `make test` builds everything.
# Usage: make_targets_test.sh SOURCE_DIR
set -eu
src=$1
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v make >/dev/null 2>&1 || { echo "make not found"; exit 1; }

# Fixed settings, and none inherited from a calling make (`make test PRESET=asan` passes its
# variables down through MAKEFLAGS).
plan() {
  env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL \
    make --no-print-directory -n -C "$src" PRESET=release JOBS=2 CI= "$@"
}
builds() { grep -E '^cmake --build ' || true; }

demo=$(plan demo | builds)
[ "$demo" = "cmake --build build/release -j 2 --target aerosens" ] \
  || fail "make demo builds: '$demo'"
plan demo | grep -q '^bash scripts/demo.sh build/release/apps/aerosens ' \
  || fail "make demo does not run scripts/demo.sh on the program"

install=$(plan install PREFIX=/opt/x | builds)
[ "$install" = "cmake --build build/release -j 2 --target aerosens_installed" ] \
  || fail "make install builds: '$install'"
plan install PREFIX=/opt/x | grep -q '^cmake --install build/release --prefix /opt/x$' \
  || fail "make install does not install into PREFIX"

all=$(plan test | builds)
[ "$all" = "cmake --build build/release -j 2" ] || fail "make test builds: '$all'"
plan test | grep -q '^ctest --test-dir build/release ' || fail "make test does not run ctest"
echo "make_targets_test: ok"
