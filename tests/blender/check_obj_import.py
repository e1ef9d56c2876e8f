"""Run by Blender (run_blender_test.py): imports an OBJ that hairgen wrote with Blender's own OBJ
importer (File > Import > Wavefront) and checks that every segment arrived.

    blender -b --factory-startup --python-exit-code 1 --python check_obj_import.py -- \
        FILE.obj FILE.hair FILE.json

FILE.hair and FILE.json (--stats) come from the same generation: the strands and their wisps as
written, read with tools/blender/hair_studio_files.py. Checked, for every wisp: one mesh object
`wisp_<id>`, its vertices the wisp's points in order (bit for bit, the import's axis conversion
set to none), its edges exactly the segments (i, i+1) within each strand, so the edge count is
points - strands; and in all, edges = points - strands of the whole file. Exit code 1 on a
mismatch.
"""

import array
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "blender"))
import hair_studio_files  # noqa: E402


def fail(message):
    print(f"check_obj_import: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def main(obj_path, hair_path, summary_path):
    hair = hair_studio_files.read_hair_file(hair_path)
    hair_studio_files.wisps_from_summary(summary_path, hair)
    # Expected, per wisp id in file order: its strands' point counts and its points.
    wisps = {}
    first = 0
    for wisp_id, n in zip(hair.wisp_ids, hair.sizes):
        sizes, points = wisps.setdefault(wisp_id, ([], []))
        sizes.append(n)
        points.extend(hair.points[3 * first:3 * (first + n)])
        first += n

    bpy.ops.wm.read_factory_settings(use_empty=True)
    # forward Y, up Z: Blender's own axes, so the importer keeps the file's coordinates.
    result = bpy.ops.wm.obj_import(filepath=obj_path, forward_axis="Y", up_axis="Z")
    if result != {"FINISHED"}:
        fail(f"obj_import returned {result}")
    meshes = {o.name: o for o in bpy.context.scene.objects if o.type == "MESH"}
    expected_names = {f"wisp_{i}" for i in wisps}
    if set(meshes) != expected_names:
        missing = sorted(expected_names - set(meshes))[:5]
        extra = sorted(set(meshes) - expected_names)[:5]
        fail(f"{len(meshes)} mesh objects for {len(wisps)} wisps (missing {missing}, "
             f"unexpected {extra})")

    total_edges = total_vertices = 0
    for wisp_id, (sizes, points) in wisps.items():
        mesh = meshes[f"wisp_{wisp_id}"].data
        n_points = len(points) // 3
        if len(mesh.vertices) != n_points:
            fail(f"wisp_{wisp_id}: {len(mesh.vertices)} vertices, wrote {n_points}")
        if len(mesh.polygons) != 0:
            fail(f"wisp_{wisp_id}: {len(mesh.polygons)} faces, wrote none")
        coordinates = [0.0] * (3 * n_points)
        mesh.vertices.foreach_get("co", coordinates)
        # foreach_get gives doubles of Blender's float32 values: compared as float32.
        got = array.array("f", coordinates)
        if got != array.array("f", points):
            bad = next(i for i in range(len(points)) if got[i] != points[i])
            fail(f"wisp_{wisp_id}: vertex {bad // 3} is {coordinates[bad - bad % 3:][:3]}, "
                 f"wrote {list(points[bad - bad % 3:][:3])}")
        vertex_pairs = [0] * (2 * len(mesh.edges))
        mesh.edges.foreach_get("vertices", vertex_pairs)
        edges = {tuple(sorted(vertex_pairs[i:i + 2])) for i in range(0, len(vertex_pairs), 2)}
        expected = set()
        start = 0
        for n in sizes:
            expected.update((start + i, start + i + 1) for i in range(n - 1))
            start += n
        if len(mesh.edges) != len(expected) or edges != expected:
            fail(f"wisp_{wisp_id}: {len(mesh.edges)} edges ({len(edges & expected)} of them "
                 f"segments we wrote) for {len(expected)} segments written")
        total_edges += len(mesh.edges)
        total_vertices += len(mesh.vertices)
    segments = hair.point_count - hair.curve_count
    if total_edges != segments or total_vertices != hair.point_count:
        fail(f"{total_edges} edges and {total_vertices} vertices for {segments} segments of "
             f"{hair.point_count} points")
    print(f"check_obj_import: OK: Blender {bpy.app.version_string} imported {len(wisps)} "
          f"objects, {total_vertices} vertices, {total_edges} edges = every one of the "
          f"{segments} segments of {hair.curve_count} strands")


if __name__ == "__main__":
    main(*sys.argv[sys.argv.index("--") + 1:])
