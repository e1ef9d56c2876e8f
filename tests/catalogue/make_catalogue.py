#!/usr/bin/python3
"""Writes the catalogue of broken inputs (tests/catalogue/) and its MANIFEST.tsv.

Run with Debian's interpreter from anywhere:

    /usr/bin/python3 tests/catalogue/make_catalogue.py

It is deterministic (no clock, no randomness, fixed float formatting): running it again rewrites
the same bytes, so `git status` after a run shows only what a change to this script changed.

Every entry is one call to `entry(...)` below: the file's path (relative to this folder), its
kind (mesh, style or hair: which loader reads it), what loading must give, the message
substring (or, for "ok", the conditions that must hold), a one-line description and the bytes.
An entry whose bytes are None is a file committed as found (a fuzzer's crash input, say): the
script checks that it exists and lists it. tests/libhair/test_catalogue.cpp reads MANIFEST.tsv;
docs/reliability.md says how to add an entry.

The folder `valid/` holds well-formed files: the head and style the broken styles refer to and
seeds for the fuzzers (tests/fuzz/). They are not in the manifest.
"""

import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

ENTRIES = []


def entry(path, kind, expect, substring, description, data):
    assert kind in ("mesh", "style", "hair"), kind
    assert "\t" not in substring and "\t" not in description and "\n" not in description
    ENTRIES.append((path, kind, expect, substring, description, data))


def write(path, data):
    full = os.path.join(HERE, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    if isinstance(data, str):
        data = data.encode("utf-8")
    with open(full, "wb") as f:
        f.write(data)


def num(v):
    """Shortest text that reads back as the same double (Python's repr), integers without '.0'."""
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


# --- meshes ---------------------------------------------------------------------------------

OCTA_V = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


def octahedron_faces():
    """8 triangles, counter-clockwise seen from outside (as tests/libhair/mesh_fixtures.h)."""
    faces = []
    for sx in range(2):
        for sy in range(2):
            for sz in range(2):
                x, y, z = sx, 2 + sy, 4 + sz
                faces.append((x, y, z) if (sx + sy + sz) % 2 == 0 else (x, z, y))
    return faces


OCTA_F = octahedron_faces()


def obj_text(vertices, faces, one_based=True):
    lines = ["# Hair Studio catalogue"]
    lines += ["v %s %s %s" % tuple(num(c) if isinstance(c, (int, float)) else c for c in v)
              for v in vertices]
    lines += ["f " + " ".join(str(i + 1 if one_based else i) for i in f) for f in faces]
    return "\n".join(lines) + "\n"


def off_text(vertices, faces, counts=None):
    nv, nf = counts if counts else (len(vertices), len(faces))
    lines = ["OFF", "%d %d 0" % (nv, nf)]
    lines += ["%s %s %s" % tuple(num(c) if isinstance(c, (int, float)) else c for c in v)
              for v in vertices]
    lines += ["%d " % len(f) + " ".join(str(i) for i in f) for f in faces]
    return "\n".join(lines) + "\n"


def ply_header(nv, nf, fmt="binary_little_endian", index_type="int"):
    return ("ply\nformat %s 1.0\ncomment Hair Studio catalogue\nelement vertex %d\n"
            "property float x\nproperty float y\nproperty float z\nelement face %d\n"
            "property list uchar %s vertex_indices\nend_header\n" % (fmt, nv, nf, index_type)
            ).encode("ascii")


def ply_body(vertices, faces, endian="<"):
    body = b"".join(struct.pack(endian + "3f", *v) for v in vertices)
    for f in faces:
        body += struct.pack(endian + "B", len(f)) + struct.pack(endian + "%di" % len(f), *f)
    return body


def ply_binary(vertices, faces, counts=None):
    nv, nf = counts if counts else (len(vertices), len(faces))
    return ply_header(nv, nf) + ply_body(vertices, faces)


def ply_ascii(vertices, faces, counts=None):
    nv, nf = counts if counts else (len(vertices), len(faces))
    text = ply_header(nv, nf, "ascii").decode("ascii")
    text += "".join("%s %s %s\n" % tuple(num(c) for c in v) for v in vertices)
    text += "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)
    return text


def normal_of(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    w = [c[i] - a[i] for i in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    return [x / length for x in n]


def stl_binary(vertices, faces, header=b"Hair Studio catalogue", count=None):
    header = header.ljust(80, b" ")[:80]
    body = b""
    for f in faces:
        a, b, c = (vertices[i] for i in f)
        body += struct.pack("<3f", *normal_of(a, b, c))
        body += struct.pack("<9f", *a, *b, *c) + b"\0\0"
    return header + struct.pack("<I", len(faces) if count is None else count) + body


def stl_ascii(vertices, faces):
    lines = ["solid catalogue"]
    for f in faces:
        a, b, c = (vertices[i] for i in f)
        lines.append("  facet normal %s %s %s" % tuple(num(x) for x in normal_of(a, b, c)))
        lines.append("    outer loop")
        for p in (a, b, c):
            lines.append("      vertex %s %s %s" % tuple(num(x) for x in p))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid catalogue")
    return "\n".join(lines) + "\n"


def icosphere(level, radius):
    """A subdivided icosahedron: unique vertices, counter-clockwise outward triangles."""
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
             (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [tuple(c / math.sqrt(sum(x * x for x in v)) for c in v) for v in verts]
    for _ in range(level):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = [(verts[a][i] + verts[b][i]) / 2.0 for i in range(3)]
                n = math.sqrt(sum(x * x for x in m))
                verts.append(tuple(x / n for x in m))
                cache[key] = len(verts) - 1
            return cache[key]

        new_faces = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new_faces
    # Rounded to 6 decimals so the OBJ text is exactly what the loader reads.
    verts = [tuple(round(radius * c, 6) for c in v) for v in verts]
    return verts, faces


# --- styles ---------------------------------------------------------------------------------

HEAD_V, HEAD_F = icosphere(2, 10.0)


def centroid(t):
    return [sum(HEAD_V[i][k] for i in HEAD_F[t]) / 3.0 for k in range(3)]


# The sidecar scalp: triangles whose centroid lies above y = 2 (the top of the sphere).
SCALP = [t for t in range(len(HEAD_F)) if centroid(t)[1] > 2.0]
NOT_SCALP = next(t for t in range(len(HEAD_F)) if t not in SCALP)


def key_strand(t, count=4, step=1.5):
    c = centroid(t)
    n = math.sqrt(sum(x * x for x in c))
    d = [x / n for x in c]
    root = [10.0 * x for x in d]
    return [[round(root[k] + i * step * d[k] + (0.3 * i if k == 2 else 0.0), 6) for k in range(3)]
            for i in range(count)]


def params(**overrides):
    p = {"density": 50.0, "length_sd": 0.02, "max_offset": 0.15, "offset_growth": 0.05,
         "shape_variation": 0.0, "samples_per_segment": 4, "parameterization": "uniform",
         "root_sampling": "uniform"}
    p.update(overrides)
    return p


def wisp(wid=1, name="crown", triangles=None, points=None, **param_overrides):
    triangles = triangles if triangles is not None else SCALP[:2]
    points = points if points is not None else key_strand(triangles[0])
    w = {"id": wid, "name": name, "colour": [0.35, 0.22, 0.12], "triangles": triangles,
         "control_points": [{"position": p} for p in points], "params": {"density": 50.0},
         "seed": 7}
    w["params"].update(param_overrides)
    return w


def style(head_path="../valid/head.obj", wisps=None, **top):
    doc = {"format": "hair-studio-style", "version": 1, "name": "catalogue", "seed": 1,
           "units": {"name": "cm", "cm_per_unit": 1.0},
           "head": {"path": head_path, "sha256": "",
                    "symmetry_plane": {"point": [0.0, 0.0, 0.0], "normal": [1.0, 0.0, 0.0]}},
           "scalp": [], "defaults": {"params": params(), "new_wisp_length": 3.0,
                                     "new_wisp_control_points": 4},
           "wisps": [wisp()] if wisps is None else wisps}
    doc.update(top)
    return doc


def js(doc):
    return json.dumps(doc, indent=1, allow_nan=False) + "\n"


def with_path(doc, keys, value):
    """A copy of `doc` with doc[k0][k1]... = value (None deletes the key)."""
    doc = json.loads(json.dumps(doc))
    node = doc
    for k in keys[:-1]:
        node = node[k]
    if value is None:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return doc


# --- hair files -----------------------------------------------------------------------------

STRANDS = [[(0, 0, 0), (0, 1, 0), (0, 2, 0.5), (0, 3, 1)],
           [(1, 0, 0), (1, 1, 0), (1, 2, 0.5)],
           [(2, 0, 0), (2, 1, 0), (2, 2, 0.5), (2, 3, 1), (2, 4, 1.5)]]


def hair_file(strands, flags=0x13, strand_count=None, point_count=None, segments=None,
              default_segments=3, signature=b"HAIR"):
    n = sum(len(s) for s in strands)
    h = signature + struct.pack("<IIII", len(strands) if strand_count is None else strand_count,
                                n if point_count is None else point_count, flags,
                                default_segments)
    h += struct.pack("<ff3f", 0.005, 0.0, 0.35, 0.22, 0.12)
    h += b"Hair Studio catalogue".ljust(88, b"\0")
    body = b""
    if flags & 1:
        segs = segments if segments is not None else [len(s) - 1 for s in strands]
        body += b"".join(struct.pack("<H", k) for k in segs)
    if flags & 2:
        body += b"".join(struct.pack("<3f", *p) for s in strands for p in s)
    if flags & 16:
        body += b"".join(struct.pack("<3f", 0.35, 0.22, 0.12) for s in strands for p in s)
    return h + body


def usc_data(strands, strand_count=None, point_counts=None):
    b = struct.pack("<i", len(strands) if strand_count is None else strand_count)
    for k, s in enumerate(strands):
        b += struct.pack("<i", len(s) if point_counts is None else point_counts[k])
        b += b"".join(struct.pack("<3f", *p) for p in s)
    return b


def tfx_file(strands_count, per_strand, positions, version=4.0, offset=160, announce=None):
    h = struct.pack("<fIII", version, strands_count if announce is None else announce,
                    per_strand, offset)
    h += struct.pack("<4I", 0, 0, 0, 0) + b"\0" * 128
    return h + b"".join(struct.pack("<4f", *p, 1.0) for p in positions)


def tfx3_file(strands_count, per_strand, positions, follow=0, offset=296, version=3.0):
    """TressFX 3 (TressFXFileObject, 296 bytes): version, strands, vertices per strand, follow
    strands per guide, bothEndsImmovable, 31 reserved, 6 offsets (vertices first), 32 reserved;
    then float3 positions."""
    h = struct.pack("<fIIII", version, strands_count, per_strand, follow, 0) + b"\0" * 124
    h += struct.pack("<6I", offset, 0, 0, 0, 0, 0) + b"\0" * 128
    return h + b"".join(struct.pack("<3f", *p) for p in positions)


def obj_polylines(strands, extra=""):
    lines = ["# Hair Studio catalogue", "o wisp_1"]
    k = 1
    for s in strands:
        lines += ["v %s %s %s" % tuple(num(c) for c in p) for p in s]
        lines.append("l " + " ".join(str(k + i) for i in range(len(s))))
        k += len(s)
    return "\n".join(lines) + "\n" + extra


def usda(prims):
    out = ['#usda 1.0', '(', '    defaultPrim = "Hair"', '    metersPerUnit = 0.01',
           '    upAxis = "Y"', ')', '', 'def Xform "Hair"', '{']
    for name, counts, points in prims:
        out += ['    def BasisCurves "%s"' % name, '    {', '        uniform token type = "linear"',
                '        int[] curveVertexCounts = [%s]' % ", ".join(map(str, counts)),
                '        point3f[] points = [%s]' % ", ".join(
                    "(%s, %s, %s)" % tuple(num(c) for c in p) for p in points), '    }']
    out.append('}')
    return "\n".join(out) + "\n"


# --- the catalogue --------------------------------------------------------------------------

def catalogue():
    V, F = OCTA_V, OCTA_F

    # Meshes.
    entry("mesh/empty.obj", "mesh", "MeshException", "no triangles (empty file)",
          "0-byte OBJ", b"")
    entry("mesh/empty.stl", "mesh", "MeshException", "no triangles (empty file)",
          "0-byte STL (neither ASCII nor binary)", b"")
    entry("mesh/only_vertices.obj", "mesh", "MeshException", "no triangles",
          "OBJ with vertices and no faces", obj_text(V, []))
    entry("mesh/only_vertices.ply", "mesh", "MeshException", "no triangles",
          "binary PLY with 6 vertices and 0 faces", ply_binary(V, []))
    nan_v = list(V)
    nan_v[2] = (0.0, float("nan"), 0.0)
    entry("mesh/nan_vertex.ply", "mesh", "MeshException", "vertex 2 has a non-finite coordinate",
          "binary PLY whose vertex 2 has a NaN y", ply_binary(nan_v, F))
    inf_v = list(V)
    inf_v[4] = (0.0, 0.0, float("inf"))
    entry("mesh/inf_vertex.stl", "mesh", "MeshException", "non-finite coordinate",
          "binary STL with an infinite z", stl_binary(inf_v, F))
    entry("mesh/nan_vertex.obj", "mesh", "MeshException", "non-finite coordinate",
          "OBJ text 'v nan 0 0'", obj_text([V[0], ("nan", 0, 0)] + V[2:], F))
    entry("mesh/inf_vertex.off", "mesh", "MeshException", "non-finite coordinate",
          "OFF text with 1e999 (beyond double range)", off_text([("1e999", 0, 0)] + V[1:], F))
    entry("mesh/index_out_of_range.obj", "mesh", "MeshException", "out of range",
          "OBJ face 'f 1 2 4' with 3 vertices",
          obj_text(V[:3], [(0, 1, 2), (0, 1, 3)]))
    entry("mesh/index_far_out_of_range.obj", "mesh", "MeshException", "vertex 99",
          "OBJ face 'f 1 2 99' with 3 vertices", obj_text(V[:3], [(0, 1, 98)]))
    bad = list(F)
    bad[3] = (bad[3][0], 6, bad[3][2])
    entry("mesh/index_out_of_range.ply", "mesh", "MeshException",
          "polygon 3 refers to vertex 6", "binary PLY face 3 naming vertex 6 of 6",
          ply_binary(V, bad))
    entry("mesh/index_out_of_range.off", "mesh", "MeshException",
          "polygon 3 refers to vertex 6", "OFF face 3 naming vertex 6 of 6", off_text(V, bad))
    neg = list(F)
    neg[0] = (0, -1, 2)
    entry("mesh/negative_index.ply", "mesh", "MeshException", "refers to vertex -1",
          "binary PLY face with index -1", ply_binary(V, neg))
    entry("mesh/degenerate_only.obj", "mesh", "MeshException",
          "all 3 polygons are degenerate",
          "OBJ whose faces all repeat a vertex or are zero-area",
          obj_text([(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0)], [(0, 0, 1), (0, 1, 2), (3, 3, 3)]))
    entry("mesh/degenerate_mixed.obj", "mesh", "ok", "triangles=8;dropped_degenerate=3;outward",
          "octahedron plus a repeated-index, a collinear and a 2-vertex face: dropped, counted",
          obj_text(V + [(2, 0, 0), (3, 0, 0)], F + [(0, 0, 2), (0, 6, 7), (2, 4)]))
    entry("mesh/zero_area_only.stl", "mesh", "MeshException", "degenerate",
          "ASCII STL of one triangle with three collinear vertices",
          stl_ascii([(0, 0, 0), (1, 0, 0), (2, 0, 0)], [(0, 1, 2)]))
    # Three triangles on the edge (0, 1): a fin; orienting splits it into manifold pieces.
    entry("mesh/non_manifold_edge.obj", "mesh", "ok", "triangles=3;vertices>=5",
          "three triangles sharing one edge (non-manifold): loads, edge split by orienting",
          obj_text([(0, 0, 0), (1, 0, 0), (0.5, 1, 0), (0.5, -1, 0), (0.5, 0, 1)],
                   [(0, 1, 2), (1, 0, 3), (0, 1, 4)]))
    flipped = [f if k not in (1, 4, 6) else (f[0], f[2], f[1]) for k, f in enumerate(F)]
    entry("mesh/inconsistent_winding.obj", "mesh", "ok",
          "triangles=8;flipped_triangles=3;outward",
          "octahedron with 3 faces wound the other way: repaired, outward, counted",
          obj_text(V, flipped))
    entry("mesh/inside_out.stl", "mesh", "ok", "triangles=8;flipped_triangles=8;outward",
          "ASCII STL octahedron with every face inward: turned outward",
          stl_ascii(V, [(f[0], f[2], f[1]) for f in F]))
    entry("mesh/ply_10M_faces_truncated.ply", "mesh", "IOException",
          "truncated binary PLY: element 'face' declares 10000000 items",
          "binary PLY header declaring 10 million faces, file holds 8",
          ply_binary(V, F, counts=(6, 10_000_000)))
    entry("mesh/stl_10M_triangles_truncated.stl", "mesh", "IOException",
          "header declares 10000000 triangles",
          "binary STL header declaring 10 million triangles, file holds 8",
          stl_binary(V, F, count=10_000_000))
    entry("mesh/ply_lying_face_count.ply", "mesh", "IOException", "after its last element",
          "binary PLY declaring 4 faces but holding 8 (the rest is trailing data)",
          ply_binary(V, F, counts=(6, 4)))
    lie = ply_binary(V, F)
    cut_at = len(ply_header(6, 8)) + 6 * 12 + 7 * 13
    lie = lie[:cut_at] + b"\xc8" + lie[cut_at + 1:]  # the last face's list count: 200
    entry("mesh/ply_lying_list_count.ply", "mesh", "IOException", "truncated binary PLY",
          "binary PLY whose last face claims 200 indices", lie)
    entry("mesh/ply_big_endian_lie.ply", "mesh", "MeshException", "out of range",
          "little-endian data under a binary_big_endian header",
          ply_header(6, 8, "binary_big_endian") + ply_body(V, F))
    entry("mesh/ply_ascii_huge_count.ply", "mesh", "IOException",
          "declares 4000000000 items",
          "ASCII PLY declaring 4 billion vertices, holding 6",
          ply_ascii(V, F, counts=(4_000_000_000, 8)))
    entry("mesh/ply_negative_count.ply", "mesh", "IOException", "bad PLY header line",
          "PLY header 'element vertex -5'", ply_binary(V, F, counts=(-5, 8)))
    entry("mesh/ply_no_end_header.ply", "mesh", "IOException", "end_header",
          "PLY header never ended", b"ply\nformat ascii 1.0\nelement vertex 3\n")
    entry("mesh/ply_unknown_type.ply", "mesh", "IOException", "unknown PLY type",
          "PLY property of type 'float128'",
          ply_header(6, 8).replace(b"property float x", b"property float128 x") +
          ply_body(V, F))
    entry("mesh/obj_negative_relative.obj", "mesh", "ok", "triangles=2;vertices=4",
          "OBJ faces with valid relative (negative) indices",
          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf -4 -3 -2\nf -4 -2 -1\n")
    entry("mesh/obj_negative_out_of_range.obj", "mesh", "MeshException", "vertex -9",
          "OBJ face 'f -1 -2 -9' with 3 vertices", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n")
    entry("mesh/stl_binary_solid_header.stl", "mesh", "ok", "triangles=8;outward",
          "binary STL whose 80-byte header starts with 'solid ' (told apart by its exact size)",
          stl_binary(V, F, header=b"solid binary exporter header"))
    entry("mesh/stl_binary_solid_header_truncated.stl", "mesh", "IOException",
          "truncated binary STL",
          "binary STL with a 'solid ' header, cut in its 5th triangle",
          stl_binary(V, F, header=b"solid binary exporter header")[:84 + 50 * 4 + 20])
    entry("mesh/stl_ascii_cut.stl", "mesh", "IOException", "ASCII STL",
          "ASCII STL cut in the middle of a facet",
          stl_ascii(V, F)[:len(stl_ascii(V, F)) // 2])
    entry("mesh/off_huge_count.off", "mesh", "IOException", "1000000000 vertices",
          "OFF header declaring a billion vertices, holding 6",
          off_text(V, F, counts=(1_000_000_000, 8)))
    entry("mesh/ply_vertex_without_properties.ply", "mesh", "IOException",
          "without any property",
          "PLY vertex element of 900 items and no property (CGAL would push a point per item)",
          b"ply\nformat ascii 1.0\nelement vertex 900\nelement face 0\nend_header\n")
    entry("mesh/ply_element_count_beyond_file.ply", "mesh", "ok", "triangles=8",
          "PLY element of 10^15 items without properties (CGAL looped over every one): skipped",
          ply_header(6, 8).replace(b"end_header", b"element junk 1000000000000000\nend_header") +
          ply_body(V, F))
    int_header = ply_header(6, 8).replace(b"property float", b"property int")
    entry("mesh/ply_int_coordinates.ply", "mesh", "ok", "triangles=8;outward",
          "binary PLY with int x, y, z (CGAL's reader dereferenced a null pointer on them)",
          int_header + b"".join(struct.pack("<3i", *v) for v in V) +
          b"".join(struct.pack("<B3i", 3, *f) for f in F))
    entry("mesh/ply_ascii_list_count_huge.ply", "mesh", "IOException", "truncated ASCII PLY",
          "ASCII PLY face whose list count is 4,000,000,000",
          ply_ascii(V, F).replace("\n3 ", "\n4000000000 ", 1))
    entry("mesh/off_face_count_huge.off", "mesh", "IOException", "declares 4000000000 vertices",
          "OFF face line '4000000000 0 1 2' (CGAL sizes the polygon from it)",
          off_text(V, F).replace("\n3 ", "\n4000000000 ", 1))
    entry("mesh/off_homogeneous_zero_w.off", "mesh", "MeshException", "homogeneous coordinate w = 0",
          "4OFF vertex with w = 0 (a CGAL assertion before OFF was read here)",
          "4OFF\n6 8 0\n" + "".join("%d %d %d 0\n" % v for v in V) +
          "".join("3 %d %d %d\n" % f for f in F))
    entry("mesh/obj_index_zero.obj", "mesh", "MeshException", "OBJ indices start at 1",
          "OBJ face 'f 0 1 2'", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    entry("mesh/stl_binary_trailing.stl", "mesh", "IOException", "but the file has",
          "binary STL of 8 triangles with 7 bytes more", stl_binary(V, F) + b"garbage")
    entry("mesh/garbage.obj", "mesh", "FormatException",
          "NUL byte at line 2 (byte 211): not a text file",
          "binary noise named .obj", bytes((i * 97 + 13) % 256 for i in range(512)))
    entry("mesh/unknown_extension.xyz", "mesh", "IOException", "unknown mesh format",
          "a mesh file with an extension no reader knows", obj_text(V, F))
    # Indices CGAL reads as int: one past 2^31 ended the face, which was then dropped as
    # degenerate and the mesh accepted. Every OBJ is re-scanned; the message names the line.
    entry("mesh/obj_index_4000000000.obj", "mesh", "MeshException",
          "obj_index_4000000000.obj:5: face 0 refers to vertex 4000000000, out of range (3 vertices)",
          "OBJ face 'f 1 2 4000000000' with 3 vertices (beyond int32)",
          obj_text(V[:3], []) + "f 1 2 4000000000\n")
    entry("mesh/obj_index_beyond_int64.obj", "mesh", "MeshException",
          ":5: face 0 refers to vertex 99999999999999999999, out of range",
          "OBJ face index 99999999999999999999 (beyond int64)",
          obj_text(V[:3], []) + "f 1 2 99999999999999999999\n")
    entry("mesh/obj_relative_before_first.obj", "mesh", "MeshException",
          ":4: face 0 refers to vertex -3, out of range (2 vertices before it)",
          "OBJ face 'f -1 -2 -3' after 2 vertices (4 more follow it)",
          obj_text(V[:2], []) + "f -1 -2 -3\n" + obj_text(V[2:], [(0, 1, 2)]).split("\n", 1)[1])
    entry("mesh/obj_negative_beyond_int64.obj", "mesh", "MeshException",
          ":5: face 0 refers to vertex -99999999999999999999, out of range",
          "OBJ face index -99999999999999999999 (beyond int64)",
          obj_text(V[:3], []) + "f 1 2 -99999999999999999999\n")
    entry("mesh/obj_nul_byte.obj", "mesh", "FormatException",
          "NUL byte at line 4 (byte 41)", "OBJ whose third vertex line starts with a NUL byte",
          obj_text(V[:2], [])[:41] + "\0" + obj_text(V, F)[42:])
    entry("mesh/all_nul.obj", "mesh", "FormatException", "NUL byte at line 1 (byte 0)",
          "4096 NUL bytes named .obj (a sparse file's start)", b"\0" * 4096)
    entry("mesh/off_nul_byte.off", "mesh", "FormatException", "NUL byte at line 2",
          "ASCII OFF with a NUL byte in its counts line", "OFF\n8 \0 0\n")
    entry("mesh/all_nul.ply", "mesh", "IOException", "not a PLY file",
          "4096 NUL bytes named .ply: refused from its first bytes", b"\0" * 4096)
    entry("mesh/stl_zero_triangles.stl", "mesh", "MeshException",
          "no triangles (its binary STL header declares 0)",
          "binary STL header declaring 0 triangles, then NUL padding", b"\0" * 4096)

    # Styles. The head they name is valid/head.obj (an icosphere of radius 10 cm, its sidecar
    # scalp the triangles above y = 2).
    base = style()
    entry("style/empty.json", "style", "DocumentException", "empty file", "0-byte style", b"")
    entry("style/invalid_utf8.json", "style", "DocumentException", "UTF-8",
          "a wisp name holding the byte 0xff",
          js(base).replace('"crown"', '"cr\\u0000own"').encode("utf-8").replace(
              b"\\u0000", b"\xff"))
    entry("style/truncated.json", "style", "DocumentException", "not valid JSON at line",
          "a style cut in half", js(base)[: len(js(base)) // 2])
    entry("style/top_level_array.json", "style", "DocumentException",
          "the top level must be a JSON object", "a JSON array instead of an object", "[1, 2]\n")
    entry("style/wrong_format.json", "style", "DocumentException", "not a Hair Studio style",
          "format 'blender-hair'", js(with_path(base, ["format"], "blender-hair")))
    entry("style/version_newer.json", "style", "DocumentException",
          "supporting format version 99", "version 99, newer than this build reads",
          js(with_path(base, ["version"], 99)))
    entry("style/version_string.json", "style", "DocumentException",
          "version: must be an integer", "version \"1\" (a string)",
          js(with_path(base, ["version"], "1")))
    entry("style/version_zero.json", "style", "DocumentException", "unknown format version 0",
          "version 0", js(with_path(base, ["version"], 0)))
    entry("style/missing_wisps.json", "style", "DocumentException",
          "wisps: missing required field", "no 'wisps' key", js(with_path(base, ["wisps"], None)))
    entry("style/missing_units.json", "style", "DocumentException",
          "units: missing required field", "no 'units' key", js(with_path(base, ["units"], None)))
    entry("style/density_string.json", "style", "DocumentException",
          "params.density: must be a number, got the string \"high\"",
          "density \"high\"", js(with_path(base, ["wisps", 0, "params", "density"], "high")))
    entry("style/triangles_string.json", "style", "DocumentException",
          "triangles: must be an array", "triangles \"1,2\"",
          js(with_path(base, ["wisps", 0, "triangles"], "1,2")))
    entry("style/name_number.json", "style", "DocumentException", "name: must be a string",
          "wisp name 5", js(with_path(base, ["wisps", 0, "name"], 5)))
    entry("style/unknown_key.json", "style", "DocumentException", "densty: unknown key",
          "a typo 'densty' in a wisp's params",
          js(with_path(base, ["wisps", 0, "params"], {"densty": 50.0})))
    entry("style/duplicate_key.json", "style", "DocumentException", "seed: duplicate key",
          "the top-level key 'seed' twice",
          js(base).replace('"seed": 1,', '"seed": 1,\n "seed": 2,', 1))
    entry("style/duplicate_wisp_id.json", "style", "DocumentException", "duplicate wisp id 1",
          "two wisps with id 1",
          js(style(wisps=[wisp(1, "a"), wisp(1, "b", triangles=SCALP[2:3])])))
    entry("style/triangle_beyond_mesh.json", "style", "DocumentException",
          "triangle 5000 is out of range (the head has 320 triangles)",
          "a wisp triangle id beyond the head's 320",
          js(with_path(base, ["wisps", 0, "triangles"], [SCALP[0], 5000])))
    entry("style/triangle_uint32_overflow.json", "style", "DocumentException",
          "must be an integer in [0, 4294967295], got 4294967296",
          "a triangle id of 2^32", js(with_path(base, ["wisps", 0, "triangles"], [4294967296])))
    entry("style/triangle_not_on_scalp.json", "style", "DocumentException",
          "is not on the head's scalp", "a wisp triangle below the scalp",
          js(with_path(base, ["wisps", 0, "triangles"], [SCALP[0], NOT_SCALP])))
    entry("style/triangle_listed_twice.json", "style", "DocumentException", "is listed twice",
          "a wisp listing one triangle twice",
          js(with_path(base, ["wisps", 0, "triangles"], [SCALP[0], SCALP[1], SCALP[0]])))
    entry("style/scalp_beyond_mesh.json", "style", "DocumentException",
          "scalp[2]: triangle 999 is out of range", "the style's scalp list names triangle 999",
          js(with_path(base, ["scalp"], SCALP[:2] + [999])))
    entry("style/control_point_nan_string.json", "style", "DocumentException",
          "position[1]: must be a number, got the string \"NaN\"",
          "a control point coordinate \"NaN\" (JSON has no NaN)",
          js(with_path(base, ["wisps", 0, "control_points", 1, "position", 1], "NaN")))
    entry("style/control_point_1e999.json", "style", "DocumentException",
          "too large to represent", "a control point coordinate 1e999",
          js(with_path(base, ["wisps", 0, "control_points", 1, "position", 0], "BIG")).replace(
              '"BIG"', "1e999"))
    entry("style/control_point_null.json", "style", "DocumentException",
          "position[0]: must be a number, got null", "a control point coordinate null",
          js(with_path(base, ["wisps", 0, "control_points", 2, "position"], [None, 1.0, 2.0])))
    entry("style/one_control_point.json", "style", "DocumentException",
          "must have at least 2 control points, got 1", "a key strand of one control point",
          js(with_path(base, ["wisps", 0, "control_points"],
                       base["wisps"][0]["control_points"][:1])))
    entry("style/repeated_control_point.json", "style", "DocumentException",
          "must differ from the previous control point", "two equal consecutive control points",
          js(with_path(base, ["wisps", 0, "control_points", 1],
                       base["wisps"][0]["control_points"][0])))
    entry("style/too_many_control_points.json", "style", "DocumentException",
          "1001 control points, more than the 1000",
          "a key strand of 1001 control points",
          json.dumps(with_path(base, ["wisps", 0, "control_points"],
                               [{"position": [0, 0, i]} for i in range(1001)]),
                     separators=(",", ":")) + "\n")
    entry("style/density_absurd.json", "style", "DocumentException",
          "density: must be a number in [0, 2000], got 1e+12",
          "density 1e12 strands/cm^2",
          js(with_path(base, ["wisps", 0, "params", "density"], 1e12)))
    entry("style/density_negative.json", "style", "DocumentException",
          "density: must be a number in [0, 2000]", "density -5",
          js(with_path(base, ["wisps", 0, "params", "density"], -5)))
    entry("style/samples_per_segment_huge.json", "style", "DocumentException",
          "samples_per_segment: must be an integer in [1, 64]", "samples_per_segment 1000000",
          js(with_path(base, ["wisps", 0, "params", "samples_per_segment"], 1000000)))
    entry("style/seed_negative.json", "style", "DocumentException", "seed: must be an integer",
          "a wisp seed of -1", js(with_path(base, ["wisps", 0, "seed"], -1)))
    entry("style/colour_out_of_range.json", "style", "DocumentException",
          "colour[1]: must be a number in [0, 1]", "a colour component of 7",
          js(with_path(base, ["wisps", 0, "colour"], [0.1, 7, 0.1])))
    entry("style/frame_rotation_not_unit.json", "style", "DocumentException",
          "must be a unit quaternion", "a frame rotation of length 2",
          js(with_path(base, ["wisps", 0, "control_points", 0, "frame_rotation"], [2, 0, 0, 0])))
    entry("style/head_missing.json", "style", "HeadNotFoundException", "no_such_head.obj was not found",
          "the head file the style names does not exist",
          js(with_path(base, ["head", "path"], "no_such_head.obj")))
    # The whole sphere's scalp at the densest allowed density with the finest sampling: about
    # 1.3 million strands of up to 1,217 points, some 18 GB: refused before anything is made.
    dense = wisp(triangles=SCALP, points=key_strand(SCALP[0], count=20, step=0.8),
                 density=2000.0, samples_per_segment=64)
    entry("style/over_memory_budget.json", "style", "InvalidInputException",
          "over the memory budget",
          "density 2000 over the whole scalp, 64 samples a segment: ~18 GB, refused",
          js(style(wisps=[dense])))
    blue = wisp(triangles=SCALP, points=key_strand(SCALP[0], count=20, step=0.8),
                density=2000.0, samples_per_segment=64, root_sampling="blue_noise")
    entry("style/blue_noise_over_memory_budget.json", "style", "InvalidInputException",
          "over the memory budget",
          "as over_memory_budget with blue-noise roots: refused before the candidates are drawn",
          js(style(wisps=[blue])))
    # 10,000 nested arrays in an extension key ("x-" keys are allowed and ignored). Before the
    # depth limit, every open level kept its JSON path: memory grew with the square of the depth
    # (100,000 levels exhausted it).
    deep = '{"x-deep": ' + "[" * 10000 + "]" * 10000 + ", " + js(base)[1:]
    entry("style/deep_nesting.json", "style", "DocumentException", "nested deeper than 100 levels",
          "10,000 nested arrays in an extension key", deep)
    entry("style/trailing_garbage.json", "style", "DocumentException", "not valid JSON",
          "a valid style followed by more text", js(base) + "{}\n")
    # Issue 11, reading in time linear in the file: duplicates are found by the reader's own
    # document builder, by a scan in small objects and a hash set in large ones, and wisp ids
    # through a hash map, each message naming both places.
    many_keys = json.loads(js(base))
    for k in range(40):
        many_keys["x-note-%d" % k] = k
    entry("style/duplicate_key_in_large_object.json", "style", "DocumentException",
          "x-note-7: duplicate key",
          "40 extension keys at the top level, then x-note-7 again (the large-object check)",
          js(many_keys)[:-2] + ',\n "x-note-7": 0\n}\n')
    far = [wisp(i, "w%d" % i, triangles=[SCALP[i % len(SCALP)]]) for i in range(199)]
    far.append(wisp(17, "late", triangles=[SCALP[5]]))
    entry("style/duplicate_wisp_id_far_apart.json", "style", "DocumentException",
          'wisps[199] (id 17 "late").id: duplicate wisp id 17, already used by wisps[17] '
          '(id 17 "w17")',
          "200 wisps, the last one repeating the id of wisp 17", js(style(wisps=far)))
    text = js(base)
    cut = text.index("\n", text.index("\n") + 1) + 1
    entry("style/nul_byte.json", "style", "FormatException", "NUL byte at line 3 (byte %d)" % cut,
          "a style with a NUL byte at the start of its third line (nlohmann: 'unexpected end')",
          text[:cut] + "\0" + text[cut:])
    entry("style/all_nul.json", "style", "FormatException", "NUL byte at line 1 (byte 0)",
          "4096 NUL bytes named .json (a sparse file's start)", b"\0" * 4096)

    # Hair files.
    entry("hair/empty.hair", "hair", "FormatException", "empty file", "0-byte HAIR file", b"")
    entry("hair/truncated_header.hair", "hair", "FormatException",
          "shorter than the 128-byte HAIR header", "a HAIR file cut at byte 50",
          hair_file(STRANDS)[:50])
    entry("hair/bad_signature.hair", "hair", "FormatException", "signature is not 'HAIR'",
          "'HAIX' instead of 'HAIR'", hair_file(STRANDS, signature=b"HAIX"))
    entry("hair/unknown_flags.hair", "hair", "FormatException", "unknown array flags 0x113",
          "array flag bit 8 set", hair_file(STRANDS, flags=0x113))
    entry("hair/segments_mismatch.hair", "hair", "FormatException", "segments",
          "segment counts summing to more points than the header's",
          hair_file(STRANDS, segments=[3, 2, 9]))
    entry("hair/point_count_mismatch.hair", "hair", "FormatException", "hair/point_count_mismatch",
          "header point count 13, arrays hold 12", hair_file(STRANDS, point_count=13))
    entry("hair/point_count_overflow.hair", "hair", "FormatException",
          "4294967295 points, over the limit", "header point count 2^32 - 1",
          hair_file(STRANDS, point_count=0xFFFFFFFF))
    entry("hair/strand_count_overflow.hair", "hair", "FormatException", "hair/strand_count",
          "header strand count 2^32 - 1 with a segments array",
          hair_file(STRANDS, strand_count=0xFFFFFFFF))
    nan_strands = [list(s) for s in STRANDS]
    nan_strands[1][2] = (1.0, float("nan"), 0.5)
    entry("hair/nan_point.hair", "hair", "FormatException", "strand 1 point 2 has a non-finite",
          "a NaN coordinate", hair_file(nan_strands))
    entry("hair/usc_negative_count.data", "hair", "FormatException",
          "negative strand count -3", "USC .data with strand count -3",
          usc_data(STRANDS, strand_count=-3))
    entry("hair/usc_negative_point_count.data", "hair", "FormatException",
          "strand 1 has a negative point count -2", "USC .data with a strand of -2 points",
          usc_data(STRANDS, point_counts=[4, -2, 5]))
    entry("hair/usc_huge_strand_count.data", "hair", "FormatException",
          "2147483647 strands need at least", "USC .data announcing 2^31 - 1 strands",
          usc_data(STRANDS, strand_count=0x7FFFFFFF))
    entry("hair/usc_trailing_bytes.data", "hair", "FormatException", "trailing bytes",
          "USC .data announcing 2 strands, holding 3", usc_data(STRANDS, strand_count=2))
    positions = [p for s in STRANDS for p in s[:3]]
    entry("hair/tfx_lying_strand_count.tfx", "hair", "FormatException", "(truncated)",
          "TressFX announcing 1,000,000 strands of 3 vertices, holding 3",
          tfx_file(3, 3, positions, announce=1_000_000))
    entry("hair/tfx_version3.tfx", "hair", "FormatException",
          "verticesOffset 0 points into the 296-byte header",
          "TressFX 4 layout labelled version 3 (read as TressFX 3: byte 144 holds 0)",
          tfx_file(3, 3, positions, version=3.0))
    entry("hair/tfx_version2.tfx", "hair", "FormatException", "is not a TressFX 3 or 4 file",
          "TressFX header of version 2", tfx_file(3, 3, positions, version=2.0))
    entry("hair/tfx_offset_in_header.tfx", "hair", "FormatException",
          "points into the 160-byte header", "TressFX position offset 16",
          tfx_file(3, 3, positions, offset=16))
    entry("hair/tfx3_short_header.tfx", "hair", "FormatException",
          "shorter than the 296-byte TressFX 3 header", "TressFX 3 cut at 160 bytes",
          tfx3_file(3, 3, positions)[:160])
    entry("hair/tfx3_truncated.tfx", "hair", "FormatException", "(truncated)",
          "TressFX 3 announcing 3 strands of 3 vertices, holding 2",
          tfx3_file(3, 3, positions[:6]))
    entry("hair/tfx3_huge_product.tfx", "hair", "FormatException", "over the limit",
          "TressFX 3 announcing 2^32 - 1 strands of 2^32 - 1 vertices",
          tfx3_file(0xFFFFFFFF, 0xFFFFFFFF, []))
    entry("hair/tfx_huge_product.tfx", "hair", "FormatException", "over the limit",
          "TressFX announcing 2^32 - 1 strands of 2^32 - 1 vertices",
          struct.pack("<fIII", 4.0, 0xFFFFFFFF, 0xFFFFFFFF, 160) + b"\0" * 144)
    entry("hair/obj_l_out_of_range.obj", "hair", "FormatException",
          "'l' vertex index 13 is out of range (12 vertices defined so far)",
          "OBJ polyline naming vertex 13 of 12", obj_polylines(STRANDS, "l 1 13\n"))
    entry("hair/obj_l_negative_out_of_range.obj", "hair", "FormatException",
          "'l' vertex index -20 is out of range", "OBJ polyline 'l -1 -20'",
          obj_polylines(STRANDS, "l -1 -20\n"))
    entry("hair/obj_l_zero.obj", "hair", "FormatException", "'l' vertex index 0 is out of range",
          "OBJ polyline 'l 0 1' (OBJ is 1-based)", obj_polylines(STRANDS, "l 0 1\n"))
    entry("hair/obj_faces_only.obj", "hair", "FormatException", "a mesh, not hair",
          "a triangle mesh read as hair", obj_text(V, F))
    entry("hair/usda_counts_not_summing.usda", "hair", "FormatException",
          "curveVertexCounts sum to 5 but points has 4 entries",
          "USDA BasisCurves whose counts sum to 5 for 4 points",
          usda([("wisp_1", [2, 3], STRANDS[0])]))
    entry("hair/usda_negative_count.usda", "hair", "FormatException", "negative",
          "USDA curveVertexCounts holding -2", usda([("wisp_1", [6, -2], STRANDS[0])]))
    entry("hair/usda_unterminated.usda", "hair", "FormatException", "not closed",
          "USDA cut inside a prim", usda([("wisp_1", [4], STRANDS[0])])[:-3])
    entry("hair/usda_crate.usd", "hair", "FormatException", "binary USD (crate)",
          "a binary crate file", b"PXR-USDC" + b"\0" * 88)
    entry("hair/usda_no_curves.usda", "hair", "FormatException", "no 'def BasisCurves' prim",
          "USDA with an Xform and no curves", usda([]))
    text = usda([("wisp_1", [4], STRANDS[0])])
    entry("hair/usda_nul_byte.usda", "hair", "FormatException", "NUL byte at line 2 (byte 10)",
          "USDA with a NUL byte after its header line", text[:10] + "\0" + text[10:])
    entry("hair/usda_all_nul.usda", "hair", "FormatException", "not a USD ASCII file",
          "4096 NUL bytes named .usda: refused from its first bytes", b"\0" * 4096)
    text = obj_polylines(STRANDS)
    entry("hair/obj_nul_byte.obj", "hair", "FormatException", "NUL byte at line 2 (byte 24)",
          "OBJ polylines whose second line starts with a NUL byte", text[:24] + "\0" + text[25:])
    # The prim parser recurses: 100,000 levels overflowed the stack before the depth limit.
    entry("hair/usda_deep_prims.usda", "hair", "FormatException", "nested deeper than 256 levels",
          "USDA with 5,000 nested prims", "#usda 1.0\n" + 'def"a"{' * 5000 + "}" * 5000 + "\n")

    # Fuzzer findings, committed as found (tests/fuzz/, docs/reliability.md).
    for name, kind, expect, substring, description in FUZZ_FINDINGS:
        entry(name, kind, expect, substring, description, None)


# Files the fuzzers found, committed as they were found: (path, kind, expected, substring,
# description).
FUZZ_FINDINGS = [
    ("fuzz/ply_property_before_element.ply", "mesh", "IOException", "bad PLY format line",
     "fuzz_mesh_ply: a property line before any element (undefined behaviour in CGAL's reader)"),
    ("fuzz/ply_header_read_differently.ply", "mesh", "IOException", "bad PLY format line",
     "fuzz_mesh_ply: line 2 is CGAL's format line whatever its first word: its element unseen"),
    ("fuzz/ply_oom_no_end_header_line.ply", "mesh", "IOException", "bad PLY format line",
     "fuzz_mesh_ply: 'end_header' only inside another line: CGAL read on, an 800 MB point array"),
    ("fuzz/ply_oom_vertex_without_properties.ply", "mesh", "IOException", "bad PLY format line",
     "fuzz_mesh_ply: headers read differently by CGAL and the check: an 800 MB point array"),
    ("fuzz/ply_integer_x_null_pointer.ply", "mesh", "IOException", "has no 'vertex_indices' list",
     "fuzz_mesh_ply: an int32 x (CGAL's reader dereferenced a null pointer)"),
    ("fuzz/ply_oom_ascii_list_count.ply", "mesh", "IOException", "two properties named 'ft'",
     "fuzz_mesh_ply: an ASCII list count of 4,090,000,000 read by CGAL (a 16 GB list buffer)"),
    ("fuzz/off_negative_face_count.off", "mesh", "IOException",
     "vertex count '-1' is not a non-negative integer",
     "fuzz_mesh_off: a face of -1 vertices (undefined behaviour in CGAL's OFF scanner)"),
    ("fuzz/hair_strand_count_without_segments.hair", "hair", "FormatException",
     "default segments hold",
     "fuzz_hair_hair: 2 billion strands without a segments array (an 8 GB reserve before the check)"),
]


def valid_files():
    write("valid/head.obj", obj_text(HEAD_V, HEAD_F))
    write("valid/head.scalp.txt", "# triangles whose centroid has y > 2\n" +
          "".join("%d\n" % t for t in SCALP))
    write("valid/head.ply", ply_binary(HEAD_V, HEAD_F))
    write("valid/head.stl", stl_binary(HEAD_V, HEAD_F))
    write("valid/head.off", off_text(HEAD_V, HEAD_F))
    write("valid/style.json", js(style(head_path="head.obj",
                                       wisps=[wisp(), wisp(2, "fringe", triangles=SCALP[5:8],
                                                           root_sampling="blue_noise")])))
    write("valid/strands.hair", hair_file(STRANDS))
    write("valid/strands.data", usc_data(STRANDS + [[(5, 5, 5)]]))
    write("valid/strands.tfx", tfx_file(3, 3, [p for s in STRANDS for p in s[:3]]))
    write("valid/strands3.tfx", tfx3_file(3, 3, [p for s in STRANDS for p in s[:3]], follow=2))
    write("valid/strands.obj", obj_polylines(STRANDS))
    write("valid/strands.usda", usda([("wisp_1", [len(s) for s in STRANDS],
                                       [p for s in STRANDS for p in s])]))


def main():
    valid_files()
    catalogue()
    seen = set()
    lines = ["# file\tkind\texpected\tmessage substring (or, for ok, conditions)\tdescription"]
    for path, kind, expect, substring, description, data in ENTRIES:
        assert path not in seen, path
        seen.add(path)
        if data is None:
            assert os.path.exists(os.path.join(HERE, path)), "missing committed file " + path
        else:
            write(path, data)
        lines.append("\t".join([path, kind, expect, substring, description]))
    write("MANIFEST.tsv", "\n".join(lines) + "\n")
    print("make_catalogue: %d entries, MANIFEST.tsv written" % len(ENTRIES))


if __name__ == "__main__":
    main()
