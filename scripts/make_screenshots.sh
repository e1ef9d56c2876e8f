#!/usr/bin/env bash
# Makes the pictures of the application (README, docs/user-guide.md) from the real program
# (release build) under Xvfb: the main window with the smooth demo style and a wisp selected, a
# close-up of a control point being edited with its styling arrows, and the Statistics dock for
# the whole style with the scalp coloured by root density (seen from above, hair and key strands
# hidden). Deterministic up to the software renderer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
app=build/release/app/hairstudio
shot() { xvfb-run -a -s "-screen 0 1600x1000x24" "$app" "$@"; }
shot --select-wisp 120 --screenshot docs/images/hairstudio_main_window.png
shot --select-wisp 96 --select-point 2 --view side --frame-selected --screenshot docs/images/edited_wisp_axes.png
shot --show-statistics style --density-map --hide hair,keys --view top --screenshot docs/images/statistics_dock.png
# Reference hair: the curly demo style generated (10 %) as USD, imported over the smooth demo style
# and compared with it (the Comparison tab); key strands hidden.
reference=$(mktemp -d)/curly_short.usda
build/release/hairgen/hairgen generate --style data/styles/curly_short.json --preview 0.1 --out "$reference"
shot --import-hair "$reference" --show-statistics comparison --hide keys --screenshot docs/images/reference_comparison.png
rm -rf "$(dirname "$reference")"
