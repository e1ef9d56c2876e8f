"""Readers, in plain Python (no Blender, no numpy), for the hair files Hair Studio writes.

- HAIR (Cem Yuksel's format, `hairgen generate --out x.hair`): any file of the format, read as
  docs/hair-formats.md lays it out: header, segments, points, thickness, transparency, colours.
- USDA: the BasisCurves files Hair Studio's writer makes (`--out x.usda`, either
  `--usd-wisp-groups` layout), and nothing else. This is a strict reader of that layout, line by
  line, not a USD parser: anything else is refused with the line and what was expected. Open other
  USD files with Blender's own USD importer (File > Import > Universal Scene Description).
- A summary (`hairgen generate --stats x.json`): the strand range of every wisp, which a HAIR
  file does not have.

Both readers return a `HairCurves`. import_hair_curves.py turns one into a Blender Curves object;
tests/blender/ checks both against hairgen's own reader.
"""

import array
import json
import math
import re
import struct
import sys

__all__ = ["HairCurves", "HairFileError", "read_hair_file", "read_usda", "read_hair",
           "wisps_from_summary"]


class HairFileError(Exception):
    """A file that is not what the reader reads; the message names the file and the place."""


class HairCurves:
    """Strands as flat arrays.

    points: array('f') of x, y, z per point, curve after curve, in the file's own coordinates.
    sizes: list of point counts, one a curve.
    wisp_ids: one int a curve (the wisp it belongs to), or None when the file does not say.
    colours: one (r, g, b) a curve, or None.
    radii: array('f') of one radius a point (half the file's thickness or width: both are
        diameters), or None when the file has none.
    meters_per_unit: the file's unit (USD metersPerUnit), or None (HAIR has none).
    up_axis: "Y" or "Z" for USD, None for HAIR.
    """

    def __init__(self):
        self.points = array.array("f")
        self.sizes = []
        self.wisp_ids = None
        self.colours = None
        self.radii = None
        self.meters_per_unit = None
        self.up_axis = None

    @property
    def curve_count(self):
        return len(self.sizes)

    @property
    def point_count(self):
        return len(self.points) // 3


# --- HAIR -------------------------------------------------------------------------------------

_HAIR_HEADER = struct.Struct("<4sIIII f f 3f 88s")
_SEGMENTS, _POINTS, _THICKNESS, _TRANSPARENCY, _COLOURS = 1, 2, 4, 8, 16


def _float_array(data, offset, count, path, what):
    end = offset + 4 * count
    if end > len(data):
        raise HairFileError(f"{path}: the {what} array ({count} floats from byte {offset}) ends "
                            f"at byte {end}, past the file's {len(data)} bytes (truncated)")
    values = array.array("f")
    values.frombytes(data[offset:end])
    if sys.byteorder != "little":
        values.byteswap()
    return values, end


def read_hair_file(path):
    """Reads a HAIR file. Each strand's colour is its first point's (Hair Studio writes its
    wisp's colour at every point); radii are half the thickness (array or header default)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 128:
        raise HairFileError(f"{path}: {len(data)} bytes, shorter than the 128-byte HAIR header")
    (signature, strands, points, flags, default_segments, default_thickness, _transparency,
     *_colour, _info) = _HAIR_HEADER.unpack_from(data, 0)
    if signature != b"HAIR":
        raise HairFileError(f"{path}: byte 0: not a HAIR file (signature {signature!r})")
    if flags & ~0x1F:
        raise HairFileError(f"{path}: byte 12: unknown array flags 0x{flags:x}")
    if not flags & _POINTS:
        raise HairFileError(f"{path}: byte 12: the file has no points array")
    offset = 128
    hair = HairCurves()
    if flags & _SEGMENTS:
        end = offset + 2 * strands
        if end > len(data):
            raise HairFileError(f"{path}: the segments array ends at byte {end}, past the "
                                f"file's {len(data)} bytes (truncated)")
        segments = array.array("H")
        segments.frombytes(data[offset:end])
        if sys.byteorder != "little":
            segments.byteswap()
        hair.sizes = [s + 1 for s in segments]
        offset = end
    else:
        hair.sizes = [default_segments + 1] * strands
    if sum(hair.sizes) != points:
        raise HairFileError(f"{path}: the strands hold {sum(hair.sizes)} points, the header "
                            f"says {points}")
    hair.points, offset = _float_array(data, offset, 3 * points, path, "points")
    if flags & _THICKNESS:
        thickness, offset = _float_array(data, offset, points, path, "thickness")
        hair.radii = array.array("f", (0.5 * t for t in thickness))
    else:
        hair.radii = array.array("f", [0.5 * default_thickness]) * points
    if flags & _TRANSPARENCY:
        _, offset = _float_array(data, offset, points, path, "transparency")
    if flags & _COLOURS:
        colours, offset = _float_array(data, offset, 3 * points, path, "colours")
        hair.colours = []
        first = 0
        for n in hair.sizes:
            hair.colours.append(tuple(colours[3 * first:3 * first + 3]))
            first += n
    if offset != len(data):
        raise HairFileError(f"{path}: {len(data) - offset} bytes after the last array "
                            f"(byte {offset})")
    if not all(math.isfinite(v) for v in hair.points):
        raise HairFileError(f"{path}: a point has a non-finite coordinate")
    return hair


def wisps_from_summary(path, hair):
    """Sets hair.wisp_ids from a summary (`hairgen generate --stats FILE.json`) of the same
    generation: its wisps' strand ranges must cover the curves in order."""
    with open(path, encoding="utf-8") as f:
        summary = json.load(f)
    if summary.get("format") != "hair-studio-summary":
        raise HairFileError(f"{path}: not a Hair Studio summary (hairgen generate --stats)")
    ids = []
    for w in summary["wisps"]:
        if w["first_strand"] != len(ids):
            raise HairFileError(f"{path}: wisp {w['id']} starts at strand {w['first_strand']}, "
                                f"expected {len(ids)}")
        ids.extend([w["id"]] * w["strand_count"])
    if len(ids) != hair.curve_count:
        raise HairFileError(f"{path}: the summary's wisps hold {len(ids)} strands, the hair "
                            f"file {hair.curve_count}: not the same generation")
    hair.wisp_ids = ids


# --- USDA, as Hair Studio writes it ------------------------------------------------------------

_ATTRIBUTE = re.compile(r"^(uniform )?([a-z0-9]+(?:\[\])?) ([A-Za-z_:]+) = (.*)$")
_EXPECTED_TYPES = {
    "type": "token",
    "curveVertexCounts": "int[]",
    "points": "point3f[]",
    "widths": "float[]",
    "primvars:displayColor": "color3f[]",
    "primvars:groom_group_id": "int[]",
    "extent": "float3[]",
}


class _Lines:
    def __init__(self, path):
        self.path = path
        with open(path, encoding="utf-8") as f:
            self.lines = f.read().split("\n")
        self.index = 0

    def error(self, what, line=None):
        number = self.index if line is None else line
        return HairFileError(f"{self.path}:{number}: {what} (this reader reads the USDA that "
                             f"Hair Studio writes, docs/hair-formats.md; open other USD files "
                             f"with Blender's USD importer)")

    def next(self):
        if self.index >= len(self.lines):
            raise self.error("unexpected end of file")
        line = self.lines[self.index].strip()
        self.index += 1
        return line

    def expect(self, text):
        line = self.next()
        if line != text:
            raise self.error(f"expected '{text}', got '{line[:80]}'")


def _numbers(text, lines, kind, what):
    if not (text.startswith("[") and text.endswith("]")):
        raise lines.error(f"{what}: expected an array on one line")
    body = text[1:-1].replace("(", "").replace(")", "")
    if not body.strip():
        return []
    try:
        return [kind(v) for v in body.split(",")]
    except ValueError as e:
        raise lines.error(f"{what}: {e}") from None


def _string(text, lines, what):
    if not (len(text) >= 2 and text[0] == '"' and text[-1] == '"'):
        raise lines.error(f"{what}: expected a double-quoted string, got {text[:80]}")
    return text[1:-1]


def _read_prim(lines, name, hair, prim_ids, prim_colours):
    """The body of one `def BasisCurves` prim (after its '{')."""
    values, interpolation = {}, {}
    while True:
        line = lines.next()
        if line == "}":
            break
        m = _ATTRIBUTE.match(line)
        if not m:
            raise lines.error(f"prim {name}: expected an attribute or '}}', got '{line[:80]}'")
        uniform, type_name, attr, value = m.groups()
        if _EXPECTED_TYPES.get(attr) != type_name:
            raise lines.error(f"prim {name}: unexpected attribute '{type_name} {attr}'")
        if attr in values:
            raise lines.error(f"prim {name}: {attr} given twice")
        at = lines.index
        if value.endswith(" ("):
            value = value[:-2]
            meta = lines.next()
            m2 = re.match(r'^interpolation = "(constant|uniform|vertex)"$', meta)
            if not m2:
                raise lines.error(f"prim {name}: expected 'interpolation = \"...\"', got "
                                  f"'{meta[:80]}'")
            interpolation[attr] = m2.group(1)
            lines.expect(")")
        values[attr] = (value, at)
    for required in ("type", "curveVertexCounts", "points"):
        if required not in values:
            raise lines.error(f"prim {name}: no {required}")
    kind = _string(values["type"][0], lines, "type")
    if kind != "linear":
        raise lines.error(f"prim {name}: type '{kind}', Hair Studio writes linear curves",
                          values["type"][1])
    sizes = _numbers(values["curveVertexCounts"][0], lines, int, "curveVertexCounts")
    points = _numbers(values["points"][0], lines, float, "points")
    if len(points) != 3 * sum(sizes):
        raise lines.error(f"prim {name}: curveVertexCounts sum to {sum(sizes)} but points has "
                          f"{len(points) // 3} entries", values["points"][1])
    n_points = len(points) // 3
    hair.sizes.extend(sizes)
    hair.points.extend(points)
    if "widths" in values:
        widths = _numbers(values["widths"][0], lines, float, "widths")
        if len(widths) == 1:
            hair.radii.extend([0.5 * widths[0]] * n_points)
        elif len(widths) == n_points:
            hair.radii.extend(0.5 * w for w in widths)
        else:
            raise lines.error(f"prim {name}: {len(widths)} widths for {n_points} points",
                              values["widths"][1])
    else:
        hair.radii = None
    if "primvars:groom_group_id" in values:
        ids = _numbers(values["primvars:groom_group_id"][0], lines, int, "groom_group_id")
        if len(ids) != len(sizes):
            raise lines.error(f"prim {name}: {len(ids)} groom_group_id values for "
                              f"{len(sizes)} curves", values["primvars:groom_group_id"][1])
        prim_ids.extend(ids)
    else:
        m = re.fullmatch(r"wisp_(\d+)", name)
        if not m:
            raise lines.error(f"prim {name}: neither primvars:groom_group_id nor a wisp_<id> "
                              f"name")
        prim_ids.extend([int(m.group(1))] * len(sizes))
    if "primvars:displayColor" in values:
        flat = _numbers(values["primvars:displayColor"][0], lines, float, "displayColor")
        colours = [tuple(flat[i:i + 3]) for i in range(0, len(flat), 3)]
        if len(colours) == 1:
            prim_colours.extend(colours * len(sizes))
        elif len(colours) == len(sizes):
            prim_colours.extend(colours)
        else:
            raise lines.error(f"prim {name}: {len(colours)} displayColor values for "
                              f"{len(sizes)} curves", values["primvars:displayColor"][1])


def read_usda(path):
    """Reads a USDA file as Hair Studio writes it (either wisp grouping)."""
    lines = _Lines(path)
    if lines.next() != "#usda 1.0":
        raise lines.error("not a USD ASCII file (no '#usda 1.0' header)")
    hair = HairCurves()
    hair.radii = array.array("f")
    lines.expect("(")
    while True:
        line = lines.next()
        if line == ")":
            break
        if line.startswith("metersPerUnit = "):
            hair.meters_per_unit = float(line.split("=", 1)[1])
        elif line.startswith("upAxis = "):
            hair.up_axis = _string(line.split("=", 1)[1].strip(), lines, "upAxis")
        elif line.startswith("defaultPrim = "):
            pass
        elif line == "customLayerData = {":
            while lines.next() != "}":
                pass
        else:
            raise lines.error(f"unexpected layer metadata '{line[:80]}'")
    lines.expect("")
    lines.expect('def Xform "Hair"')
    lines.expect("{")
    ids, colours = [], []
    while True:
        line = lines.next()
        if line == "}":
            break
        if line == "":
            continue
        m = re.fullmatch(r'def BasisCurves "([A-Za-z0-9_]+)"', line)
        if not m:
            raise lines.error(f"expected 'def BasisCurves \"...\"' or '}}', got '{line[:80]}'")
        lines.expect("{")
        _read_prim(lines, m.group(1), hair, ids, colours)
    while lines.index < len(lines.lines):
        if lines.next() != "":
            raise lines.error("text after the Hair prim")
    if not hair.sizes:
        raise lines.error("no curves")
    if not all(math.isfinite(v) for v in hair.points):
        raise lines.error("a point has a non-finite coordinate")
    hair.wisp_ids = ids
    hair.colours = colours if len(colours) == len(hair.sizes) else None
    return hair


def read_hair(path, summary=None):
    """By extension: .hair (with an optional summary for the wisp ids) or .usda."""
    lower = str(path).lower()
    if lower.endswith(".hair"):
        hair = read_hair_file(path)
        if summary:
            wisps_from_summary(summary, hair)
        return hair
    if lower.endswith(".usda"):
        if summary:
            raise HairFileError(f"{path}: a USDA file names its wisps itself; no summary needed")
        return read_usda(path)
    raise HairFileError(f"{path}: expected a .hair or .usda file")
