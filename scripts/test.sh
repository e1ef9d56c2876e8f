#!/usr/bin/env bash
# Sets up (Debian packages), builds the dev preset (Debug, warnings as errors) and runs the whole
# test suite with ctest, under one Xvfb server for the VTK and Qt tests (a display of one's own is
# used when DISPLAY is already set). Real-head tests read ../shared/data/heads and skip when it is
# absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh dev
if [ -n "${DISPLAY:-}" ]; then
  ctest --preset dev -j "$(nproc)"
else
  xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset dev -j "$(nproc)"
fi
