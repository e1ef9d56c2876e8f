#!/usr/bin/env python3
"""Checks hairgen's USD ASCII export with the reference USD library (usd-core), and reads a
stage written by usd-core through hairgen's own reader.

Run by ctest (tests/usd/run_usd_test.cmake) with the interpreter of the venv that
scripts/setup.sh makes (build/venv, usd-core from PyPI):

    validate_usda.py --hairgen BIN --data DATA_DIR --work SCRATCH_DIR

Exits 0 when every check passes, 1 with a message per failed check otherwise.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys

from pxr import Gf, Tf, Usd, UsdGeom, UsdUtils, Vt

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message)
    return condition


def run(cmd, cwd):
    result = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit("command failed ({}): {}\n{}\n{}".format(
            result.returncode, " ".join(cmd), result.stdout, result.stderr))
    return result.stdout


def open_stage(path):
    """Opens `path`, failing on any diagnostic (warning or error) USD reports while opening."""
    delegate = UsdUtils.CoalescingDiagnosticDelegate()
    stage = Usd.Stage.Open(path)
    diagnostics = delegate.TakeUncoalescedDiagnostics()
    for d in diagnostics:
        check(False, "{}: diagnostic while opening: {}".format(path, d.commentary))
    check(stage is not None, "{}: usd-core cannot open it".format(path))
    return stage


def expected_size(curves, interpolation):
    if interpolation == UsdGeom.Tokens.constant:
        return 1
    if interpolation == UsdGeom.Tokens.uniform:
        return curves.ComputeUniformDataSize(Usd.TimeCode.Default())
    if interpolation in (UsdGeom.Tokens.varying, UsdGeom.Tokens.faceVarying):
        return curves.ComputeVaryingDataSize(Usd.TimeCode.Default())
    return curves.ComputeVertexDataSize(Usd.TimeCode.Default())


def check_counts_fit_type(where, counts, curve_type, basis, wrap):
    """Each curve's vertex count must be valid for its type, basis and wrap (UsdGeomBasisCurves)."""
    for i, n in enumerate(counts):
        if curve_type == UsdGeom.Tokens.linear:
            minimum = 3 if wrap == UsdGeom.Tokens.periodic else 2
            ok = n >= minimum
        elif basis == UsdGeom.Tokens.bezier:
            if wrap == UsdGeom.Tokens.periodic:
                ok = n >= 3 and n % 3 == 0
            else:
                ok = n >= 4 and (n - 4) % 3 == 0
        else:  # bspline, catmullRom
            ok = n >= (3 if wrap == UsdGeom.Tokens.periodic else 4)
        if not check(ok, "{}: curve {} has {} vertices, invalid for {} {} {}".format(
                where, i, n, curve_type, basis, wrap)):
            return


def check_basis_curves(path, stage, expected_meters_per_unit):
    check(stage.HasAuthoredMetadata("upAxis"), path + ": upAxis is not authored")
    check(UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y, path + ": upAxis is not Y")
    check(stage.HasAuthoredMetadata("metersPerUnit"), path + ": metersPerUnit is not authored")
    check(math.isclose(UsdGeom.GetStageMetersPerUnit(stage), expected_meters_per_unit,
                       rel_tol=1e-12),
          "{}: metersPerUnit {} != {}".format(path, UsdGeom.GetStageMetersPerUnit(stage),
                                              expected_meters_per_unit))
    check(stage.HasDefaultPrim() and stage.GetDefaultPrim().GetPath() == "/Hair",
          path + ": defaultPrim is not the valid prim /Hair")

    prims = 0
    total_points = 0
    for prim in stage.Traverse():
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        prims += 1
        where = "{} {}".format(path, prim.GetPath())
        curves = UsdGeom.BasisCurves(prim)
        counts = list(curves.GetCurveVertexCountsAttr().Get())
        points = curves.GetPointsAttr().Get()
        total_points += len(points)
        check(len(counts) > 0, where + ": no curves")
        check(sum(counts) == len(points),
              "{}: curveVertexCounts sum to {}, points has {}".format(where, sum(counts), len(points)))
        check(all(math.isfinite(c) for p in points for c in p), where + ": non-finite points")
        curve_type = curves.GetTypeAttr().Get()
        basis = curves.GetBasisAttr().Get()
        wrap = curves.GetWrapAttr().Get()
        check(curves.GetTypeAttr().HasAuthoredValue(), where + ": type is not authored")
        check_counts_fit_type(where, counts, curve_type, basis, wrap)

        widths = curves.GetWidthsAttr().Get()
        check(widths is not None, where + ": no widths")
        if widths is not None:
            interpolation = curves.GetWidthsInterpolation()
            check(len(widths) == expected_size(curves, interpolation),
                  "{}: {} widths for {} interpolation, expected {}".format(
                      where, len(widths), interpolation, expected_size(curves, interpolation)))
            check(all(w > 0 for w in widths), where + ": widths must be > 0")
        colour = UsdGeom.PrimvarsAPI(prim).GetPrimvar("displayColor")
        if colour and colour.HasAuthoredValue():
            values = colour.Get()
            check(len(values) == expected_size(curves, colour.GetInterpolation()),
                  "{}: {} displayColor values for {} interpolation".format(
                      where, len(values), colour.GetInterpolation()))

        extent = curves.GetExtentAttr().Get()
        computed = UsdGeom.Boundable.ComputeExtentFromPlugins(curves, Usd.TimeCode.Default())
        if check(extent is not None and len(extent) == 2, where + ": extent must hold 2 points"):
            for corner in range(2):
                for k in range(3):
                    check(math.isclose(extent[corner][k], computed[corner][k], rel_tol=1e-6,
                                       abs_tol=1e-6),
                          "{}: authored extent {} differs from usd-core's {}".format(
                              where, extent, computed))
    check(prims > 0, path + ": no BasisCurves prim")
    return prims, total_points


def run_validators(path, stage):
    """Every validator the installed usd-core registers; returns the API name used."""
    try:
        from pxr import UsdValidation
    except ImportError:
        UsdValidation = None
    if UsdValidation is not None:
        validators = UsdValidation.ValidationRegistry().GetOrLoadAllValidators()
        check(len(validators) > 0, "UsdValidation has no validators")
        errors = UsdValidation.ValidationContext(validators).Validate(stage)
        for e in errors:
            check(e.GetType() not in (UsdValidation.ValidationErrorType.Error,
                                      UsdValidation.ValidationErrorType.Warn),
                  "{}: validator {}: {} {}".format(path, e.GetValidator().GetMetadata().name
                                                  if e.GetValidator() else "?", e.GetName(),
                                                  e.GetMessage()))
        return "UsdValidation ({} validators)".format(len(validators))
    try:
        from pxr.UsdUtils.complianceChecker import ComplianceChecker
    except ImportError:
        ComplianceChecker = UsdUtils.ComplianceChecker
    checker = ComplianceChecker(arkit=False, skipARKitRootLayerCheck=True)
    checker.CheckCompliance(path)
    for message in checker.GetErrors() + checker.GetFailedChecks():
        check(False, "{}: compliance checker: {}".format(path, message))
    return "UsdUtils.ComplianceChecker"


def check_wisp_groups(hairgen, work, prims_name, primvar_name, summary_name):
    """Both wisp groupings of the same strands, read by usd-core: one BasisCurves prim per wisp
    named wisp_<id>, or one prim whose uniform int primvar groom_group_id gives each curve's wisp;
    either way each wisp's curve count is the summary's. Widths are diameters: 50 um."""
    with open(os.path.join(work, summary_name)) as f:
        summary = json.load(f)
    expected = {w["id"]: w["strand_count"] for w in summary["wisps"] if w["strand_count"] > 0}
    strands = sum(expected.values())

    stage = open_stage(os.path.join(work, prims_name))
    per_prim = {}
    for prim in stage.Traverse():
        if prim.IsA(UsdGeom.BasisCurves):
            curves = UsdGeom.BasisCurves(prim)
            per_prim[prim.GetName()] = len(curves.GetCurveVertexCountsAttr().Get())
    check(per_prim == {"wisp_{}".format(i): n for i, n in expected.items()},
          "{}: curves per prim differ from the summary's wisps".format(prims_name))

    stage = open_stage(os.path.join(work, primvar_name))
    prims = [p for p in stage.Traverse() if p.IsA(UsdGeom.BasisCurves)]
    if not check(len(prims) == 1 and prims[0].GetPath() == "/Hair/strands",
                 "{}: BasisCurves prims {}, expected /Hair/strands alone".format(
                     primvar_name, [str(p.GetPath()) for p in prims])):
        return
    curves = UsdGeom.BasisCurves(prims[0])
    primvar = UsdGeom.PrimvarsAPI(prims[0]).GetPrimvar("groom_group_id")
    if not check(primvar and primvar.HasAuthoredValue(), primvar_name + ": no groom_group_id"):
        return
    check(primvar.GetTypeName() == "int[]", "{}: groom_group_id is {}, not int[]".format(
        primvar_name, primvar.GetTypeName()))
    check(primvar.GetInterpolation() == UsdGeom.Tokens.uniform,
          "{}: groom_group_id interpolation {}".format(primvar_name, primvar.GetInterpolation()))
    ids = list(primvar.Get())
    uniform_size = curves.ComputeUniformDataSize(Usd.TimeCode.Default())
    check(len(ids) == uniform_size == strands,
          "{}: {} groom_group_id values, {} curves, {} strands".format(
              primvar_name, len(ids), uniform_size, strands))
    per_id = {}
    for i in ids:
        per_id[i] = per_id.get(i, 0) + 1
    check(per_id == expected, "{}: curves per groom_group_id differ from the summary's wisps"
          .format(primvar_name))
    check(ids == [i for i, n in expected.items() for _ in range(n)],
          primvar_name + ": groom_group_id is not the wisps in document order")
    colour = UsdGeom.PrimvarsAPI(prims[0]).GetPrimvar("displayColor")
    check(colour.GetInterpolation() == UsdGeom.Tokens.uniform and len(colour.Get()) == strands,
          "{}: displayColor {} with {} values".format(primvar_name, colour.GetInterpolation(),
                                                      len(colour.Get())))
    for name in (prims_name, primvar_name):
        stage = open_stage(os.path.join(work, name))
        for prim in stage.Traverse():
            if prim.IsA(UsdGeom.BasisCurves):
                widths = UsdGeom.BasisCurves(prim).GetWidthsAttr().Get()
                metres = widths[0] * UsdGeom.GetStageMetersPerUnit(stage)
                check(math.isclose(metres, 50e-6, rel_tol=1e-6),
                      "{} {}: width {} m, expected a 50 um diameter".format(
                          name, prim.GetPath(), metres))
    # hairgen reads the primvar layout back as the wisps, ids and all.
    info = json.loads(run([hairgen, "hair-info", "--hair", primvar_name, "--json"], work))
    check(info["strands"] == strands and info["groups"] == len(expected),
          "hair-info {}: {} strands in {} groups, wrote {} in {} wisps".format(
              primvar_name, info["strands"], info["groups"], strands, len(expected)))
    print("{}: one prim, {} curves with groom_group_id of {} wisps; {}: {} prims".format(
        primvar_name, len(ids), len(per_id), prims_name, len(per_prim)))


def check_our_reader_on_usd_core_output(hairgen, work):
    """A stage written by usd-core, read by hairgen hair-info: same counts, bounds and lengths."""
    path = os.path.join(work, "usd_core_written.usda")
    stage = Usd.Stage.CreateNew(path)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, UsdGeom.LinearUnits.millimeters)
    root = UsdGeom.Xform.Define(stage, "/Groom")
    stage.SetDefaultPrim(root.GetPrim())
    root.AddTranslateOp().Set(Gf.Vec3d(0, 0, 0))
    groups = {
        "/Groom/fringe": [[(0.0, 0.0, 0.0), (0.1, 1.0 / 3.0, 2.5), (0.2, 0.7, 5.0)],
                          [(1e-8, -1.5, 3.25), (12345.678, 0.3, -0.0)]],
        "/Groom/back/crown": [[(-1.0, -2.0, -3.0), (-1.5, -2.5, -3.5), (-2.0, -3.0, -4.0),
                               (-2.5, -3.5, -4.5)]],
    }
    UsdGeom.Scope.Define(stage, "/Groom/back")
    for prim_path, strands in groups.items():
        curves = UsdGeom.BasisCurves.Define(stage, prim_path)
        curves.CreateTypeAttr(UsdGeom.Tokens.linear)
        curves.CreateCurveVertexCountsAttr(Vt.IntArray([len(s) for s in strands]))
        points = Vt.Vec3fArray([Gf.Vec3f(*p) for s in strands for p in s])
        curves.CreatePointsAttr(points)
        curves.GetPointsAttr().Set(Vt.Vec3fArray([Gf.Vec3f(9, 9, 9)] * len(points)), 1.0)
        curves.CreateWidthsAttr(Vt.FloatArray([0.05]))
        curves.SetWidthsInterpolation(UsdGeom.Tokens.constant)
        curves.CreateExtentAttr(UsdGeom.Boundable.ComputeExtentFromPlugins(
            curves, Usd.TimeCode.Default()))
    stage.GetRootLayer().Save()

    info = json.loads(run([hairgen, "hair-info", "--hair", path, "--json"], work))
    # What usd-core itself reads back: the float32 points of every BasisCurves prim.
    reopened = open_stage(path)
    points, lengths, counts = [], [], []
    for prim in reopened.Traverse():
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        curves = UsdGeom.BasisCurves(prim)
        values = list(curves.GetPointsAttr().Get())
        first = 0
        for n in curves.GetCurveVertexCountsAttr().Get():
            strand = values[first:first + n]
            first += n
            counts.append(n)
            points.extend(strand)
            lengths.append(sum(math.dist(strand[i - 1], strand[i]) for i in range(1, n)))
    check(info["format"] == "USDA", "hair-info format: " + str(info["format"]))
    check(info["strands"] == len(counts), "hair-info strands {} != {}".format(info["strands"], len(counts)))
    check(info["points"] == len(points), "hair-info points {} != {}".format(info["points"], len(points)))
    check(info["groups"] == len(groups), "hair-info groups {} != {}".format(info["groups"], len(groups)))
    check(info["units"]["name"] == "mm", "hair-info units: " + str(info.get("units")))
    check(info["up_axis"] == "Z", "hair-info up_axis: " + str(info.get("up_axis")))
    for k in range(3):
        check(info["bbox_min"][k] == min(p[k] for p in points),
              "hair-info bbox_min[{}] {} != {}".format(k, info["bbox_min"][k], min(p[k] for p in points)))
        check(info["bbox_max"][k] == max(p[k] for p in points),
              "hair-info bbox_max[{}] {} != {}".format(k, info["bbox_max"][k], max(p[k] for p in points)))
    # Lengths are reported in cm whatever the file's unit (the stage is in mm: 0.1 cm a unit).
    check(info.get("length_unit") == "cm", "hair-info length_unit: " + str(info.get("length_unit")))
    cm_per_unit = UsdGeom.GetStageMetersPerUnit(stage) * 100.0
    check(math.isclose(info["length"]["min"], min(lengths) * cm_per_unit, rel_tol=1e-6),
          "hair-info length min {} cm != {} cm".format(info["length"]["min"], min(lengths) * cm_per_unit))
    check(math.isclose(info["length"]["max"], max(lengths) * cm_per_unit, rel_tol=1e-6),
          "hair-info length max {} cm != {} cm".format(info["length"]["max"], max(lengths) * cm_per_unit))
    check(any("xformOps are not applied" in n for n in info["notes"]),
          "hair-info does not note the unapplied xformOps: " + str(info["notes"]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hairgen", required=True)
    parser.add_argument("--data", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    args.hairgen, args.data, args.work = (os.path.abspath(p) for p in (args.hairgen, args.data, args.work))
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    print("usd-core {}".format(".".join(str(v) for v in Usd.GetVersion())))

    style = os.path.join(args.data, "styles", "curly_short.json")
    run([args.hairgen, "generate", "--style", style, "--out", "curly.usda", "--preview", "0.02",
         "--keys", "keys.usda", "--stats", "curly.json"], args.work)
    run([args.hairgen, "generate", "--style", style, "--out", "curly_primvar.usda", "--preview",
         "0.02", "--usd-wisp-groups", "primvar", "--keys", "keys_primvar.usda"], args.work)
    api = None
    for name in ("curly.usda", "keys.usda", "curly_primvar.usda", "keys_primvar.usda"):
        path = os.path.join(args.work, name)
        stage = open_stage(path)
        if stage is None:
            continue
        prims, points = check_basis_curves(path, stage, 0.01)
        api = run_validators(path, stage)
        print("{}: {} BasisCurves prims, {} points, validated with {}".format(name, prims, points, api))

    check_wisp_groups(args.hairgen, args.work, "curly.usda", "curly_primvar.usda", "curly.json")
    check_our_reader_on_usd_core_output(args.hairgen, args.work)
    if FAILURES:
        print("{} checks failed".format(len(FAILURES)))
        return 1
    print("all USD checks passed ({})".format(api))
    return 0


if __name__ == "__main__":
    sys.exit(main())
