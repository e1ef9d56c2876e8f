"""hairstudio.Head: loading, units, and the arrays that view the head's buffers."""

import shutil
from pathlib import Path

import numpy as np
import pytest

import hairstudio as hs


def test_default_head_has_the_documented_mesh_and_scalp(head):
    # data/README.md; pinned by tests/libhair/test_default_data.cpp too.
    assert head.vertex_count == 10242
    assert head.triangle_count == 20480
    assert head.scalp_triangle_count == 6176
    assert head.units == "cm" and head.cm_per_unit == 1.0
    assert head.scalp_area_cm2 == pytest.approx(590, abs=1)
    assert len(head.content_hash) == 64
    lo, hi = head.vertices.min(axis=0), head.vertices.max(axis=0)
    np.testing.assert_allclose(lo, [-7.92, -18.80, -10.65], atol=0.005)
    np.testing.assert_allclose(hi, [7.92, 12.50, 11.43], atol=0.005)


def test_scalp_area_is_the_sum_of_its_triangle_areas(head):
    areas = head.triangle_areas[head.scalp_triangles]
    assert areas.sum() == pytest.approx(head.scalp_area, rel=1e-12)
    assert head.scalp_area_cm2 == pytest.approx(head.scalp_area, rel=1e-12)  # cm head


def test_arrays_are_read_only_views_of_the_head(head):
    for name, shape, dtype in [
        ("vertices", (10242, 3), np.float64),
        ("vertex_normals", (10242, 3), np.float64),
        ("triangles", (20480, 3), np.uint32),
        ("triangle_areas", (20480,), np.float64),
        ("scalp_triangles", (6176,), np.uint32),
    ]:
        a = getattr(head, name)
        assert a.shape == shape and a.dtype == dtype, name
        assert a.base is head, name
        assert not a.flags.owndata and not a.flags.writeable, name
        # The same memory every time: a view, not a copy.
        assert getattr(head, name).__array_interface__["data"][0] == a.__array_interface__["data"][0]
    with pytest.raises(ValueError):
        head.vertices[0, 0] = 1.0
    np.testing.assert_allclose(np.linalg.norm(head.vertex_normals, axis=1), 1.0, rtol=1e-12)
    assert np.all(np.diff(head.scalp_triangles.astype(np.int64)) > 0)


def test_units_scale_areas_to_square_centimetres():
    mm = hs.Head.load(hs.default_head_path(), units="mm")
    assert mm.units == "mm" and mm.cm_per_unit == 0.1
    assert mm.scalp_area_cm2 == pytest.approx(mm.scalp_area * 0.01, rel=1e-12)
    unitless = hs.Head.load(hs.default_head_path(), units="unitless", scale=2.5)
    assert unitless.cm_per_unit == 2.5
    assert unitless.scalp_area_cm2 == pytest.approx(unitless.scalp_area * 6.25, rel=1e-12)


def test_unknown_units_are_invalid_input():
    with pytest.raises(hs.InvalidInputError) as e:
        hs.Head.load(hs.default_head_path(), units="furlong")
    assert "furlong" in str(e.value)


def test_an_explicit_scalp_file_replaces_the_sidecar(tmp_path, head):
    scalp = tmp_path / "crown.txt"
    chosen = head.scalp_triangles[:10]
    scalp.write_text("# ten triangles\n" + "\n".join(str(t) for t in chosen) + "\n")
    h = hs.Head.load(hs.default_head_path(), scalp=scalp)
    np.testing.assert_array_equal(h.scalp_triangles, chosen)


def tetrahedron(**kwargs):
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    t = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    return hs.Head(v, t, **kwargs)


def test_a_head_from_arrays():
    h = tetrahedron(scalp=[3])
    assert (h.vertex_count, h.triangle_count) == (4, 4)
    np.testing.assert_array_equal(h.scalp_triangles, [3])
    assert h.scalp_area == pytest.approx(np.sqrt(3) / 2, rel=1e-12)
    assert h.source_path == "" and h.content_hash == ""


def test_a_head_from_bad_arrays_is_refused_with_the_index():
    with pytest.raises(hs.InvalidInputError) as e:
        hs.Head([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 7]])
    assert "triangle 0 refers to vertex 7" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.Head([[0, 0, 0], [1, 0, 0]], [[0, 1]])
    assert "triangles must be an array of shape (n, 3)" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        tetrahedron(scalp=[4])
    assert "4" in str(e.value)


def test_data_dir_is_the_build_trees_share_folder_next_to_the_module(monkeypatch):
    # Found from the module's own file (build/<preset>/python/hairstudio*.so), not compiled in.
    monkeypatch.delenv("HAIR_STUDIO_DATA", raising=False)
    data = hs.data_dir()
    assert data.parts[-3:] == ("share", "hairstudio", "data")
    assert data.parent.parent.parent == Path(hs.__file__).resolve().parent.parent
    assert (data / "mannequin_head.obj").is_file()


def test_data_dir_honours_hair_studio_data(monkeypatch, tmp_path):
    shutil.copy(hs.default_head_path(), tmp_path / "mannequin_head.obj")
    shutil.copy(hs.data_dir() / "mannequin_head.scalp.txt", tmp_path)
    (tmp_path / "styles").mkdir()
    shutil.copy(hs.demo_style_path("curly_short"), tmp_path / "styles" / "smooth_medium.json")
    monkeypatch.setenv("HAIR_STUDIO_DATA", str(tmp_path))
    assert hs.data_dir() == tmp_path
    assert hs.default_head_path() == tmp_path / "mannequin_head.obj"
    assert hs.demo_style_path("smooth_medium") == tmp_path / "styles" / "smooth_medium.json"
    assert hs.Head.load(hs.default_head_path()).triangle_count == 20480
    with pytest.raises(hs.InvalidInputError, match="curly_short"):
        hs.demo_style_path("curly_short")  # not in this data folder


def test_hair_studio_data_that_is_not_a_folder_is_an_error_naming_it(monkeypatch, tmp_path):
    monkeypatch.setenv("HAIR_STUDIO_DATA", str(tmp_path / "missing"))
    with pytest.raises(hs.IOError, match="HAIR_STUDIO_DATA=.*missing.* is not a folder"):
        hs.data_dir()
    with pytest.raises(hs.IOError, match="HAIR_STUDIO_DATA"):
        hs.default_head_path()
