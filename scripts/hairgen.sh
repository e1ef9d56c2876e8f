#!/usr/bin/env bash
# Sets up, builds the release preset and runs hairgen in out/: with no arguments it generates the
# smooth demo style on the default head into out/smooth_medium.hair.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
mkdir -p out
root=$(pwd)
cd out
exec "$root/build/release/hairgen/hairgen" "$@"
