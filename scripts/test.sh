#!/usr/bin/env bash
# Sets up (Debian packages, the usd-core venv), builds the dev preset (Debug, warnings as errors)
# and runs the whole test suite with ctest, under one Xvfb server for the VTK and Qt tests (a
# display of one's own is used when DISPLAY is already set). Real-head tests read
# ../shared/data/heads and skip when it is absent.
# Usage: scripts/test.sh [--no-setup] [ctest arguments...]
#   --no-setup  skip apt and the venv (scripts/setup.sh): configure, build and test only, for a
#               developer rerunning the suite on a machine already set up.
#   Further arguments go to ctest, e.g. `scripts/test.sh --no-setup -R libhair`.
set -euo pipefail
cd "$(dirname "$0")/.."
setup=1
if [ "${1:-}" = "--no-setup" ]; then
  setup=0
  shift
fi
if [ $setup -eq 1 ]; then
  scripts/setup.sh dev
else
  cmake --preset dev >/dev/null
  cmake --build --preset dev
fi
if [ -n "${DISPLAY:-}" ]; then
  ctest --preset dev -j "$(nproc)" "$@"
else
  xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset dev -j "$(nproc)" "$@"
fi
