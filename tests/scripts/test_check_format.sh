#!/usr/bin/env bash
# The test of scripts/check_format.sh: on a scratch copy of a few sources and .clang-format, the
# check passes; with one badly formatted line planted, it fails and names that file.
# Usage: test_check_format.sh <source dir> <scratch dir>
set -euo pipefail
src="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/libhair/src/base"
cp "$src/.clang-format" "$work/"
cp "$src/libhair/src/base/units.cpp" "$src/libhair/src/base/json_reader.h" "$work/libhair/src/base/"

"$src/scripts/check_format.sh" "$work" || { echo "FAIL: the clean copy does not pass"; exit 1; }

printf 'int  planted( ){return 1;}\n' >>"$work/libhair/src/base/units.cpp"
status=0
out=$("$src/scripts/check_format.sh" "$work" 2>&1) || status=$?
echo "$out"
if [ $status -ne 1 ]; then
  echo "FAIL: the planted violation gave exit status $status, not 1"
  exit 1
fi
if ! grep -q 'libhair/src/base/units.cpp' <<<"$out" || grep -q 'json_reader.h' <<<"$out"; then
  echo "FAIL: the report does not name exactly the planted file"
  exit 1
fi
echo "PASS: the planted violation fails the check and is named"
