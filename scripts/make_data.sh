#!/usr/bin/env bash
# Regenerates the committed files in data/ (the default mannequin head and its scalp sidecar) and
# the picture of it in docs/images/. Deterministic: rerunning gives the same files.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release
cmake --build build/release --target make_default_head
./build/release/tools/make_default_head data --preview-docs docs/images/default_head.png
