"""Imports a HAIR or USDA file from Hair Studio into Blender as a Curves object (Blender's hair
curves, 3.3 and later; tested with Debian 12's Blender 3.4.1).

    blender -b --python tools/blender/import_hair_curves.py -- FILE.{hair,usda}
            [--summary FILE.json] [--name NAME] [--save OUT.blend] [--z-up]

or, in Blender's Python console / Text Editor, with this folder on sys.path:

    import import_hair_curves
    obj = import_hair_curves.import_hair_curves("/path/hair.usda")

What the object holds:
- one curve per strand, its points at the file's coordinates (the object has no transform unless
  --z-up is given: then a rotation of +90 degrees about X, as Blender's OBJ and USD importers turn
  a Y-up file to Blender's Z-up, and for USDA a scale of metersPerUnit so that the object is in
  metres);
- the point attribute `radius`: half the file's width (USD) or thickness (HAIR), both diameters;
- the curve attribute `wisp_id` (INT): the wisp of every strand. A USDA file says it (the prim
  `wisp_<id>`, or `primvars:groom_group_id`); a HAIR file does not, so give the summary that the
  same `hairgen generate ... --stats FILE.json` wrote. Without one, a HAIR file's strands get the
  curve attribute `colour_group` instead: the index of each run of strands of one colour (Hair
  Studio writes each wisp's colour at its points, so runs are wisps unless two wisps in a row have
  the same colour);
- the curve attribute `color` (FLOAT_COLOR): the strand's colour, where the file has one.

Blender 3.4's Python API cannot resize a Curves data-block (Curves.add_curves came later), so the
curves are made as a legacy poly Curve with the right point counts, converted with
Object > Convert > Curves, and then filled with one foreach_set per attribute.
"""

import argparse
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hair_studio_files  # noqa: E402  (after the path: Blender does not add the script's folder)


def _curves_object(name, sizes):
    """A new Curves object with len(sizes) poly curves of those point counts, in the scene."""
    legacy = bpy.data.curves.new(name, "CURVE")
    legacy.dimensions = "3D"
    for n in sizes:
        spline = legacy.splines.new("POLY")
        spline.points.add(n - 1)
    obj = bpy.data.objects.new(name, legacy)
    bpy.context.scene.collection.objects.link(obj)
    for other in bpy.context.view_layer.objects.selected:
        other.select_set(False)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    result = bpy.ops.object.convert(target="CURVES")
    if result != {"FINISHED"}:
        raise RuntimeError(f"converting the strands to Curves failed: {result}")
    curves_obj = bpy.context.view_layer.objects.active
    if curves_obj.type != "CURVES":
        raise RuntimeError(f"the converted object is a {curves_obj.type}, not CURVES")
    if legacy.users == 0:
        bpy.data.curves.remove(legacy)
    curves_obj.name = name
    curves_obj.data.name = name
    return curves_obj


def _set_attribute(curves, name, kind, domain, field, values):
    attribute = curves.attributes.get(name) or curves.attributes.new(name, kind, domain)
    attribute.data.foreach_set(field, values)
    return attribute


def colour_runs(hair):
    """The index of each run of consecutive strands of one colour."""
    groups, previous, index = [], None, -1
    for colour in hair.colours:
        if colour != previous:
            index += 1
            previous = colour
        groups.append(index)
    return groups


def import_hair_curves(path, summary=None, name=None, z_up=False):
    """Reads `path` (.hair or .usda; for HAIR, `summary` gives the wisp ids) and returns the new
    Curves object, linked to the scene."""
    hair = hair_studio_files.read_hair(path, summary)
    name = name or os.path.splitext(os.path.basename(path))[0]
    obj = _curves_object(name, hair.sizes)
    curves = obj.data
    if len(curves.curves) != hair.curve_count or len(curves.points) != hair.point_count:
        raise RuntimeError(f"Blender made {len(curves.curves)} curves of {len(curves.points)} "
                           f"points for {hair.curve_count} strands of {hair.point_count} points")
    curves.position_data.foreach_set("vector", hair.points)
    if hair.radii is not None:
        _set_attribute(curves, "radius", "FLOAT", "POINT", "value", hair.radii)
    if hair.wisp_ids is not None:
        _set_attribute(curves, "wisp_id", "INT", "CURVE", "value", hair.wisp_ids)
    elif hair.colours is not None:
        _set_attribute(curves, "colour_group", "INT", "CURVE", "value", colour_runs(hair))
    if hair.colours is not None:
        rgba = [c for colour in hair.colours for c in (*colour, 1.0)]
        _set_attribute(curves, "color", "FLOAT_COLOR", "CURVE", "color", rgba)
    if z_up:
        if hair.up_axis in (None, "Y"):
            obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
        if hair.meters_per_unit:
            obj.scale = (hair.meters_per_unit,) * 3
    curves.update_tag()
    return obj


def main(argv):
    parser = argparse.ArgumentParser(
        prog="blender -b --python import_hair_curves.py --",
        description="Import a Hair Studio HAIR or USDA file as a Blender Curves object.")
    parser.add_argument("file", help=".hair or .usda file written by Hair Studio")
    parser.add_argument("--summary", help="for a .hair file: the summary (.json) hairgen "
                        "generate --stats wrote with it, for the wisp ids")
    parser.add_argument("--name", help="object name (default: the file's stem)")
    parser.add_argument("--save", help="save the scene as this .blend file")
    parser.add_argument("--z-up", action="store_true",
                        help="turn Y-up to Blender's Z-up and (USDA) scale to metres")
    args = parser.parse_args(argv)
    try:
        obj = import_hair_curves(args.file, args.summary, args.name, args.z_up)
    except hair_studio_files.HairFileError as e:
        print(f"import_hair_curves: error: {e}", file=sys.stderr)
        return 3
    attributes = sorted(a.name for a in obj.data.attributes)
    print(f"import_hair_curves: {obj.name}: {len(obj.data.curves)} curves, "
          f"{len(obj.data.points)} points, attributes {', '.join(attributes)}")
    if args.save:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.save))
    return 0


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    status = main(argv)
    if status:
        sys.exit(status)
