"""Figure parity (docs/statistics.md, "Every figure in the dock, the CLI and Python"): the numbers
hairgen prints are the module's, from the same libhair function."""

import json

import numpy as np

import hairstudio as hs

from conftest import run_hairgen


def test_hair_info_root_density_is_root_density_map(small_hair, small_head, hairgen, tmp_path):
    small_hair.write(tmp_path / "h.obj", provenance=False)
    out = run_hairgen(hairgen, "hair-info", "--hair", "h.obj", "--head", small_head.source_path,
                      "--json", cwd=tmp_path).stdout
    cli = json.loads(out)["root_density"]
    read = hs.read_hair(tmp_path / "h.obj", target_units=small_head)
    ours = hs.root_density_map(read, small_head)
    assert cli["roots"] == ours.roots == small_hair.strand_count
    assert cli["off_scalp"] == len(ours.off_scalp_strands)
    assert cli["domain_area_cm2"] == ours.domain_area_cm2
    triangles = cli["triangles"]
    assert [t["triangle"] for t in triangles] == list(ours.triangles)
    assert np.array_equal([t["roots"] for t in triangles], ours.triangle_roots)
    assert np.array_equal([t["density"] for t in triangles], ours.triangle_density)
    assert np.array_equal([t["area_cm2"] for t in triangles], ours.triangle_area_cm2)


def test_hair_info_lengths_are_length_statistics(small_hair, hairgen, tmp_path):
    small_hair.write(tmp_path / "h.hair", provenance=False)
    cli = json.loads(run_hairgen(hairgen, "hair-info", "--hair", "h.hair", "--json",
                                 cwd=tmp_path).stdout)["length"]
    ours = hs.length_statistics(hs.read_hair(tmp_path / "h.hair"))
    assert (cli["min"], cli["max"], cli["mean"], cli["sd"]) == \
        (ours.min, ours.max, ours.mean, ours.sd)
