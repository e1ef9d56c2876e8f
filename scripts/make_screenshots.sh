#!/usr/bin/env bash
# Makes the pictures of the application (README, docs/user-guide.md) from the real program
# (release build) under Xvfb: the main window with the smooth demo style and a wisp selected, a
# close-up of a control point being edited with its styling arrows, and the Statistics dock for
# the whole style with the scalp coloured by root density (seen from above, hair and key strands
# hidden), the hair drawn flat and lit side by side. Deterministic up to the software renderer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
app=build/release/app/hairstudio
shot() { xvfb-run -a -s "-screen 0 1600x1000x24" "$app" "$@"; }
shot --select-wisp 120 --screenshot docs/images/hairstudio_main_window.png
shot --select-wisp 96 --select-point 2 --view side --frame-selected --screenshot docs/images/edited_wisp_axes.png
shot --show-statistics style --density-map --hide hair,keys --view top --screenshot docs/images/statistics_dock.png
# Hair shading: the demo style with every strand, key strands hidden, from the side, flat per-wisp
# colours and lit as hair, side by side (the 3D view cropped to the head). Settings of their own,
# so that the user's kept shading and window layout do not change the picture.
shading=$(mktemp -d)
crop=380,120,460,560 # the head in the 3D view of the 1280 x 800 window fresh settings give
for mode in flat lit; do
  XDG_CONFIG_HOME="$shading/settings" shot --full-detail --shading "$mode" --hide keys --view side \
    --screenshot "$shading/$mode.png"
done
scripts/png_side_by_side.py docs/images/hair_shading_flat_lit.png \
  "$shading/flat.png:$crop" "$shading/lit.png:$crop"
rm -rf "$shading"
# Reference hair: the curly demo style generated (10 %) as USD, imported over the smooth demo style
# and compared with it (the Comparison tab); key strands hidden.
reference=$(mktemp -d)/curly_short.usda
build/release/hairgen/hairgen generate --style data/styles/curly_short.json --preview 0.1 --out "$reference"
shot --import-hair "$reference" --show-statistics comparison --hide keys --screenshot docs/images/reference_comparison.png
rm -rf "$(dirname "$reference")"
