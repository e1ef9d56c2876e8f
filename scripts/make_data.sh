#!/usr/bin/env bash
# Regenerates the committed files in data/ (the default mannequin head, its scalp sidecar and the
# demo styles on it) and the picture of the head in docs/images/. Deterministic: rerunning gives the same files.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release
cmake --build build/release --target make_default_head make_demo_styles
./build/release/tools/make_default_head data --preview-docs docs/images/default_head.png
./build/release/tools/make_demo_styles data
