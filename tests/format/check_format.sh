#!/bin/sh
# Every C++ source and header of the project is formatted as .clang-format says (Google style,
# 100 columns, comments never re-wrapped): `clang-format --dry-run --Werror` over them, so a change
# that is not formatted fails `make test`. `make format` formats the tree.
# Usage: check_format.sh SOURCE_DIR
set -u
src=$1
cd "$src" || exit 1
command -v clang-format >/dev/null 2>&1 ||
  { echo "FAIL: clang-format not found (scripts/install-deps.sh installs it)"; exit 1; }
files=$(find apps bench core examples identification python reports sweeps tests \
  -name build -prune -o \( -name '*.h' -o -name '*.cc' \) -print | sort)
[ -n "$files" ] || { echo "FAIL: no source file found under $src"; exit 1; }
# shellcheck disable=SC2086  # the file names have no spaces
if ! clang-format --dry-run --Werror $files; then
  echo "FAIL: the files above are not formatted; run \`make format\`"
  exit 1
fi
echo "check_format: $(echo "$files" | wc -l) files formatted"
