#!/usr/bin/env bash
# Regenerates the committed files in data/ (the default mannequin head, its scalp sidecar and the
# demo styles on it) and the pictures in docs/images/. Deterministic: rerunning gives the same files.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release
cmake --build build/release --target make_default_head make_demo_styles render_style
./build/release/tools/make_default_head data --preview-docs docs/images/default_head.png
./build/release/tools/make_demo_styles data
for style in smooth_medium curly_short; do
  ./build/release/tools/render_style --style "data/styles/$style.json" --out "docs/images/$style.png" \
    --views front,side,back --size 400
done
