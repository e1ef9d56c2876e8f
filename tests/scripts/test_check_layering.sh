#!/usr/bin/env bash
# The test of scripts/check_layering.sh: on a scratch copy of the tree's C/C++ sources the check
# passes; each rule, broken by one planted include, makes it fail and name the file and the rule.
# Usage: test_check_layering.sh <source dir> <scratch dir>
set -euo pipefail
src="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
if [ -e "$src/.git" ]; then
  (cd "$src" && git ls-files -z -- '*.c' '*.cpp' '*.h' | xargs -0 cp --parents -t "$work")
else
  (cd "$src" && find . -path ./build -prune -o -type f \( -name '*.c' -o -name '*.cpp' -o -name '*.h' \) \
     -print0 | xargs -0 cp --parents -t "$work")
fi
check="$src/scripts/check_layering.sh"

"$check" "$work" || { echo "FAIL: the clean copy does not pass"; exit 1; }

failures=0
# plant <file> <include line> <rule text>: the check must fail on it, naming file and rule.
plant() {
  local file="$1" line="$2" rule="$3" status=0 out
  cp "$work/$file" "$work/$file.orig"
  printf '%s\n' "$line" >>"$work/$file"
  out=$("$check" "$work" 2>&1) || status=$?
  mv "$work/$file.orig" "$work/$file"
  if [ $status -ne 1 ] || ! grep -qF "$file:" <<<"$out" || ! grep -qF "[$rule]" <<<"$out"; then
    echo "FAIL: '$line' in $file (exit status $status):"
    echo "$out"
    failures=$((failures + 1))
  else
    echo "ok: '$line' in $file is caught [$rule]"
  fi
}
plant libhair/src/base/units.cpp '#include "../../../app/StyleSession.h"' "climbs out with ../"
plant libhair/src/base/units.cpp '#include <QString>' "Qt or VTK below widgets"
plant libhair/include/hair/head/head.h '#include <vtkPolyData.h>' "Qt or VTK below widgets"
plant hairgen/main.cpp '#include <qt5/QtCore/qstring.h>' "Qt or VTK below widgets"
plant widgets/vtkHairScalpPicker.cpp '#include <QWidget>' "Qt in widgets"
plant widgets/vtkHairScalpPicker.h '#include "StyleSession.h"' "app header outside app"
plant python/bind_head.cpp '#include "MainWindow.h"' "app header outside app"
plant hairgen/cli_common.cpp '#include "base/json_reader.h"' "libhair private header outside libhair"

"$check" "$work" >/dev/null || { echo "FAIL: the restored copy does not pass"; exit 1; }
if [ $failures -gt 0 ]; then
  echo "FAIL: $failures planted violation(s) not caught"
  exit 1
fi
echo "PASS: every planted violation fails the check"
