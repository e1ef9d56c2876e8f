#!/usr/bin/env bash
# Checks that every tracked C/C++ source (.c, .cpp, .h) is formatted as .clang-format says, with
# clang-format-14 (the version scripts/setup.sh installs: another version formats differently).
# Changes nothing; lists the files that differ and exits non-zero. Run by ctest
# (format.clang_format). To fix: clang-format-14 -i <files>.
# Usage: scripts/check_format.sh [source folder]   (default: this checkout)
set -euo pipefail
root="${1:-$(dirname "$0")/..}"
cd "$root"

CLANG_FORMAT="${CLANG_FORMAT:-clang-format-14}"
if ! command -v "$CLANG_FORMAT" >/dev/null; then
  echo "check_format: $CLANG_FORMAT not found (scripts/setup.sh installs it)" >&2
  exit 2
fi

# Tracked files when this is a git checkout; every file outside build/ otherwise (a source tarball).
if [ -e .git ]; then
  mapfile -d '' files < <(git ls-files -z -- '*.c' '*.cpp' '*.h')
else
  mapfile -d '' files < <(find . -path ./build -prune -o -type f \( -name '*.c' -o -name '*.cpp' \
                            -o -name '*.h' \) -print0)
fi
if [ ${#files[@]} -eq 0 ]; then
  echo "check_format: no C/C++ sources found under $PWD" >&2
  exit 2
fi

# One clang-format process for all files (one per file takes seconds); its diagnostics name the
# files that differ ("file:line:col: error: code should be clang-formatted").
status=0
out=$("$CLANG_FORMAT" --dry-run -Werror "${files[@]}" 2>&1) || status=$?
if [ $status -ne 0 ]; then
  bad=$(printf '%s\n' "$out" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' |
        sort -u)
  if [ -z "$bad" ]; then
    printf '%s\n' "$out" >&2
    echo "check_format: $CLANG_FORMAT failed (exit status $status)" >&2
    exit 2
  fi
  echo "check_format: $(printf '%s\n' "$bad" | wc -l) of ${#files[@]} files are not formatted" \
       "($CLANG_FORMAT -i to fix):"
  printf '  %s\n' $bad
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
