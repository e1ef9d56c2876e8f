#!/usr/bin/env bash
# Sets up (Debian packages), builds the release preset and runs hairgen: with no arguments it
# generates the smooth demo style on the built-in default head into out/smooth_medium.hair.
# Any arguments are passed to hairgen (e.g. `scripts/run.sh generate --style data/styles/curly_short.json`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
mkdir -p out
root=$(pwd)
cd out
exec "$root/build/release/hairgen/hairgen" "$@"
