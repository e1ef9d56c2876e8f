"""Run by Blender (run_blender_test.py): imports hairgen's files with
tools/blender/import_hair_curves.py and checks the Curves objects against what was written.

    blender -b --factory-startup --python-exit-code 1 --python check_curves_import.py -- \
        FILE.hair FILE.json FILE.usda [FILE.usda ...]

FILE.hair, FILE.json (--stats) and the USDA files come from the same generation. The expected
strands are read here from the HAIR file's bytes with struct (not with the importer's reader), the
wisps from the summary. Checked for the HAIR file (with its summary) and for every USDA file: the
curve count, every curve's point count and first point index, every position (bit for bit:
float32 written as shortest round-trip text reads back the same), the `wisp_id` curve attribute
against the summary, the `radius` point attribute (half the 50 um diameter, in head units), and the
`color` curve attribute against the HAIR file's colours. Exit code 1 on a mismatch.
"""

import array
import json
import os
import struct
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "blender"))
import import_hair_curves  # noqa: E402


def fail(message):
    print(f"check_curves_import: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def read_expected(hair_path, summary_path):
    """(sizes, points, thickness, colours per strand) from the HAIR bytes; wisp ids per strand
    from the summary."""
    with open(hair_path, "rb") as f:
        data = f.read()
    strands, points, flags = struct.unpack_from("<4xIII", data, 0)
    if flags != 0x13:
        fail(f"{hair_path}: flags 0x{flags:x}, Hair Studio writes 0x13")
    thickness = struct.unpack_from("<f", data, 20)[0]
    sizes = [s + 1 for s in struct.unpack_from(f"<{strands}H", data, 128)]
    at = 128 + 2 * strands
    xyz = array.array("f", data[at:at + 12 * points])
    at += 12 * points
    rgb = array.array("f", data[at:at + 12 * points])
    colours, first = [], 0
    for n in sizes:
        colours.append(tuple(rgb[3 * first:3 * first + 3]))
        first += n
    with open(summary_path, encoding="utf-8") as f:
        summary = json.load(f)
    ids = [w["id"] for w in summary["wisps"] for _ in range(w["strand_count"])]
    if len(ids) != strands or summary["points"] != points:
        fail(f"{summary_path}: {len(ids)} strands, {summary['points']} points; the HAIR file "
             f"{strands}, {points}")
    return sizes, xyz, thickness, colours, ids


def check(obj, source, expected):
    sizes, xyz, thickness, colours, ids = expected
    curves = obj.data
    if obj.type != "CURVES":
        fail(f"{source}: a {obj.type} object, not CURVES")
    if len(curves.curves) != len(sizes) or len(curves.points) != len(xyz) // 3:
        fail(f"{source}: {len(curves.curves)} curves of {len(curves.points)} points, wrote "
             f"{len(sizes)} strands of {len(xyz) // 3} points")
    offsets = [0] * (len(sizes) + 1)
    curves.curve_offset_data.foreach_get("value", offsets)
    first = 0
    for i, n in enumerate(sizes):
        if offsets[i] != first or offsets[i + 1] - offsets[i] != n:
            fail(f"{source}: curve {i} has points {offsets[i]}..{offsets[i + 1]}, wrote "
                 f"{first}..{first + n}")
        first += n
    positions = array.array("f", [0.0]) * len(xyz)
    curves.position_data.foreach_get("vector", positions)
    if positions != xyz:
        bad = next(i for i in range(len(xyz)) if positions[i] != xyz[i])
        fail(f"{source}: point {bad // 3} coordinate {bad % 3} is {positions[bad]!r}, wrote "
             f"{xyz[bad]!r}")
    wisp = curves.attributes.get("wisp_id")
    if wisp is None or wisp.domain != "CURVE" or wisp.data_type != "INT":
        fail(f"{source}: no INT curve attribute wisp_id")
    got_ids = [0] * len(sizes)
    wisp.data.foreach_get("value", got_ids)
    if got_ids != ids:
        bad = next(i for i in range(len(ids)) if got_ids[i] != ids[i])
        fail(f"{source}: curve {bad} has wisp_id {got_ids[bad]}, the summary says {ids[bad]}")
    radius = array.array("f", [0.0]) * (len(xyz) // 3)
    curves.attributes["radius"].data.foreach_get("value", radius)
    half = array.array("f", [0.5 * thickness])[0]
    if any(r != half for r in radius):
        fail(f"{source}: radii from {min(radius)} to {max(radius)}, expected {half} (half the "
             f"diameter {thickness})")
    colour = curves.attributes.get("color")
    if colour is None or colour.domain != "CURVE":
        fail(f"{source}: no curve attribute color")
    rgba = array.array("f", [0.0]) * (4 * len(sizes))
    colour.data.foreach_get("color", rgba)
    for i, c in enumerate(colours):
        if tuple(rgba[4 * i:4 * i + 3]) != c:
            fail(f"{source}: curve {i} colour {tuple(rgba[4 * i:4 * i + 3])}, wrote {c}")
    print(f"check_curves_import: OK: {source}: {len(curves.curves)} curves, "
          f"{len(curves.points)} points, {len(set(got_ids))} wisps, radius {half}")


def main(hair_path, summary_path, *usda_paths):
    expected = read_expected(hair_path, summary_path)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    obj = import_hair_curves.import_hair_curves(hair_path, summary_path, name="from_hair")
    check(obj, os.path.basename(hair_path), expected)
    for path in usda_paths:
        obj = import_hair_curves.import_hair_curves(path, name=os.path.basename(path))
        check(obj, os.path.basename(path), expected)


if __name__ == "__main__":
    main(*sys.argv[sys.argv.index("--") + 1:])
