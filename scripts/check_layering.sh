#!/usr/bin/env bash
# Checks the layering rules on the #include lines of every C/C++ source (.c, .cpp, .h):
#   - no include climbs out of its folder ("../"): a layer reaches another only through the
#     include roots its target is given (the compile probes of tests/layering check those);
#   - libhair/ and the front ends beside the app (hairgen/, python/, tools/, tests/libhair/,
#     tests/fuzz/) include neither Qt nor VTK;
#   - widgets/ and tests/widgets/ include no Qt;
#   - app headers (app/*.h) are included only in app/, tests/app/ and benchmarks/ (bench_app);
#   - libhair's private headers (libhair/src/<folder>/*.h) only inside libhair/.
# Run by ctest (layering.script); exits non-zero and lists every offending line.
# Usage: scripts/check_layering.sh [source folder]   (default: this checkout)
set -euo pipefail
root="${1:-$(dirname "$0")/..}"
cd "$root"

# Tracked files when this is a git checkout; every file outside build/ otherwise (a source tarball).
if [ -e .git ]; then
  mapfile -t files < <(git ls-files -- '*.c' '*.cpp' '*.h')
else
  mapfile -t files < <(find . -path ./build -prune -o -type f \( -name '*.c' -o -name '*.cpp' \
                         -o -name '*.h' \) -print | sed 's|^\./||' | sort)
fi
# tests/layering/ holds the compile probes: includes of each layer's headers in the environment
# that may (or must not) see them, on purpose.
mapfile -t files < <(printf '%s\n' "${files[@]}" | grep -v '^tests/layering/' || true)
if [ ${#files[@]} -eq 0 ]; then
  echo "check_layering: no C/C++ sources found under $PWD" >&2
  exit 2
fi

violations=0
# report <rule> <grep -nE output lines...>
report() {
  local rule="$1"
  shift
  local line
  for line in "$@"; do
    echo "  $line    [$rule]"
    violations=$((violations + 1))
  done
}
# includes <extended regex of the included name> <files...>: the matching #include lines.
includes() {
  local pattern="$1"
  shift
  [ $# -eq 0 ] && return 0
  grep -HnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($pattern)" "$@" || true
}
in_folders() { # in_folders <folder>... : the files under those folders
  local f d
  for f in "${files[@]}"; do
    for d in "$@"; do
      [[ "$f" == "$d"/* ]] && { echo "$f"; break; }
    done
  done
}
outside_folders() { # outside_folders <folder>... : the files under none of them
  local f d inside
  for f in "${files[@]}"; do
    inside=0
    for d in "$@"; do
      [[ "$f" == "$d"/* ]] && inside=1
    done
    [ $inside -eq 0 ] && echo "$f"
  done
}

QT='Q[A-Za-z]|qt5?/|Qt[A-Z]'
VTK='vtk'

mapfile -t lines < <(includes '([^">]*/)?\.\./' "${files[@]}")
report "climbs out with ../" "${lines[@]}"

mapfile -t core < <(in_folders libhair hairgen python tools tests/libhair tests/fuzz)
mapfile -t lines < <(includes "$QT|$VTK" "${core[@]}")
report "Qt or VTK below widgets" "${lines[@]}"

mapfile -t vtk_layer < <(in_folders widgets tests/widgets)
mapfile -t lines < <(includes "$QT" "${vtk_layer[@]}")
report "Qt in widgets" "${lines[@]}"

mapfile -t app_headers < <(printf '%s\n' "${files[@]}" | sed -n 's|^app/\([^/]*\.h\)$|\1|p')
if [ ${#app_headers[@]} -gt 0 ]; then
  pattern=$(printf '%s\n' "${app_headers[@]}" | sed 's/\./\\./g' | paste -sd '|')
  mapfile -t below_app < <(outside_folders app tests/app benchmarks)
  mapfile -t lines < <(includes "([^\">]*/)?($pattern)[\">]" "${below_app[@]}")
  report "app header outside app" "${lines[@]}"
fi

mapfile -t private_headers < <(printf '%s\n' "${files[@]}" | sed -n 's|^libhair/src/\(.*\.h\)$|\1|p')
if [ ${#private_headers[@]} -gt 0 ]; then
  pattern=$(printf '%s\n' "${private_headers[@]}" | sed 's/\./\\./g' | paste -sd '|')
  mapfile -t outside_libhair < <(outside_folders libhair)
  mapfile -t lines < <(includes "($pattern)[\">]" "${outside_libhair[@]}")
  report "libhair private header outside libhair" "${lines[@]}"
fi

if [ $violations -gt 0 ]; then
  echo "check_layering: $violations include(s) break the layering (docs/architecture.md)"
  exit 1
fi
echo "check_layering: ${#files[@]} files follow the layering"
