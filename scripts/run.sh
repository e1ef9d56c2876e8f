#!/usr/bin/env bash
# Sets up (Debian packages), builds the release preset and starts Hair Studio on the built-in
# default head with the smooth demo style. Arguments go to the application
# (e.g. `scripts/run.sh data/styles/curly_short.json`, or `--head FILE --units mm`).
# Needs a display; on a machine without one: xvfb-run -a scripts/run.sh --screenshot out.png
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
exec build/release/app/hairstudio "$@"
