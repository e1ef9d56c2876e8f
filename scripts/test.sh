#!/usr/bin/env bash
# Sets up (Debian packages), builds the dev preset (Debug, warnings as errors) and runs the whole
# test suite with ctest. Real-head tests read ../shared/data/heads and skip when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh dev
ctest --preset dev -j "$(nproc)"
