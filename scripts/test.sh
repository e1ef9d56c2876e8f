#!/usr/bin/env bash
# Sets up (Debian packages, the usd-core venv), builds the dev preset (Debug, warnings as errors)
# and runs the whole test suite with ctest, under one Xvfb server for the VTK and Qt tests (a
# display of one's own is used when DISPLAY is already set). Real-head tests read
# ../shared/data/heads and skip when it is absent.
# Usage: scripts/test.sh [--no-setup] [--preset dev|release] [ctest arguments...]
#   --no-setup  skip apt and the venv (scripts/setup.sh): configure, build and test only, for a
#               developer rerunning the suite on a machine already set up.
#   --preset    the build to test: dev (Debug, the default) or release (optimised, build/release;
#               CI runs both, docs/building.md).
#   Further arguments go to ctest, e.g. `scripts/test.sh --no-setup -R libhair`.
set -euo pipefail
cd "$(dirname "$0")/.."
setup=1
preset=dev
while [ $# -gt 0 ]; do
  case "$1" in
    --no-setup) setup=0; shift ;;
    --preset)
      case "${2:-}" in
        dev|release) preset=$2 ;;
        *) echo "test.sh: --preset takes dev or release, not '${2:-}'" >&2; exit 2 ;;
      esac
      shift 2 ;;
    *) break ;;
  esac
done
if [ $setup -eq 1 ]; then
  scripts/setup.sh "$preset"
else
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
fi
start=$(date +%s)
status=0
if [ -n "${DISPLAY:-}" ]; then
  ctest --preset "$preset" -j "$(nproc)" "$@" || status=$?
else
  xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset "$preset" -j "$(nproc)" "$@" || status=$?
fi
echo "test.sh: $preset ctest took $(( $(date +%s) - start )) s, exit status $status"
exit $status
