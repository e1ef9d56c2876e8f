"""hairstudio.read_hair and transforms: hair read back from every format the module writes, the
same numpy views as generated hair, unit conversion and alignment, figures of any hair."""

import gc
import struct

import numpy as np
import pytest

import hairstudio as hs

ARRAYS = ("points", "strand_offsets", "lengths", "wisp_ids")


@pytest.fixture(scope="module")
def written(small_hair, tmp_path_factory):
    """The small style's strands written in each format the module writes."""
    folder = tmp_path_factory.mktemp("written")
    for ext in ("hair", "obj", "usda"):
        small_hair.write(folder / f"small.{ext}")
    return folder


def test_a_hair_file_reads_back_bit_for_bit(small_hair, written):
    h = hs.read_hair(written / "small.hair")
    assert isinstance(h, hs.ImportedHair) and isinstance(h, hs.Hair)
    assert h.format == "HAIR" and h.path == str(written / "small.hair") and len(h.sha256) == 64
    np.testing.assert_array_equal(h.points, small_hair.points)
    np.testing.assert_array_equal(h.strand_offsets, small_hair.strand_offsets)
    # Lengths are recomputed from the points: the polyline's, within float rounding of the
    # generator's drawn length.
    np.testing.assert_allclose(h.lengths, small_hair.lengths, rtol=1e-5)
    # HAIR has no groups: one range for the whole file, no unit, per-point wisp colours.
    assert len(h.wisps) == 1 and h.wisps[0].strand_count == small_hair.strand_count
    assert h.group_names == [""] and h.units is None and h.cm_per_unit is None
    assert h.point_colours.shape == (small_hair.point_count, 3)
    assert h.seed is None
    assert h.file_strands == small_hair.strand_count and h.dropped_strands == 0


def test_obj_and_usda_keep_the_wisps_and_usda_its_unit(small_hair, written):
    obj = hs.read_hair(written / "small.obj")
    assert [r.id for r in obj.wisps] == [r.id for r in small_hair.wisps] == [100, 101, 102]
    assert obj.group_names == ["wisp_100", "wisp_101", "wisp_102"]
    np.testing.assert_array_equal(obj.wisp_ids, small_hair.wisp_ids)
    np.testing.assert_array_equal(obj.strand_offsets, small_hair.strand_offsets)
    np.testing.assert_allclose(obj.points, small_hair.points, rtol=1e-6, atol=1e-6)
    assert obj.units is None
    usda = hs.read_hair(written / "small.usda")
    assert usda.format == "USDA" and usda.units == "cm" and usda.cm_per_unit == 1.0
    assert usda.up_axis == "Y"
    assert [r.id for r in usda.wisps] == [100, 101, 102]
    assert usda.group_names[0].endswith("wisp_100")
    np.testing.assert_array_equal(usda.points, small_hair.points)


def test_views_are_read_only_and_keep_the_hair_alive(written):
    h = hs.read_hair(written / "small.hair")
    views = {name: getattr(h, name) for name in ARRAYS + ("point_colours",)}
    copies = {k: v.copy() for k, v in views.items()}
    for name, v in views.items():
        assert not v.flags.writeable and not v.flags.owndata, name
    del h
    gc.collect()
    for name, v in views.items():
        np.testing.assert_array_equal(v, copies[name], err_msg=name)


def test_units_convert_to_the_target(written, small_head):
    mm = hs.read_hair(written / "small.hair", units="mm", target_units="cm")
    cm = hs.read_hair(written / "small.hair")
    assert mm.units == "cm"
    np.testing.assert_allclose(mm.points, cm.points / 10, rtol=1e-6)
    np.testing.assert_allclose(mm.lengths, cm.lengths / 10, rtol=1e-6)
    on_head = hs.read_hair(written / "small.usda", target_units=small_head)  # cm to cm
    assert on_head.units == small_head.units
    np.testing.assert_array_equal(on_head.points, cm.points)
    t = hs.unit_conversion("mm", "cm")
    assert t.scale == pytest.approx(0.1) and t.is_identity is False


def test_transforms_align_and_compose(small_hair, written):
    h = hs.read_hair(written / "small.obj")
    # A quarter turn about y, then a shift: x -> -z... checked against numpy.
    q = (np.cos(np.pi / 4), 0.0, np.sin(np.pi / 4), 0.0)
    turn = hs.SimilarityTransform(2.0, rotation=q, translation=(1.0, 0.0, 0.0))
    moved = h.transformed(turn)
    assert type(moved) is hs.ImportedHair and moved.group_names == h.group_names
    rot = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    expected = 2.0 * h.points.astype(np.float64) @ rot.T + [1.0, 0.0, 0.0]
    np.testing.assert_allclose(moved.points, expected, rtol=1e-6, atol=1e-5)
    np.testing.assert_allclose(moved.lengths, 2.0 * h.lengths, rtol=1e-5)
    np.testing.assert_array_equal(h.points, hs.read_hair(written / "small.obj").points)  # unchanged
    # a @ b is b first; the source keeps every transform applied since the file was read.
    shift = hs.SimilarityTransform(translation=(0.0, 0.5, 0.0))
    both = moved.transformed(shift)
    assert both.source.transform.translation == pytest.approx((1.0, 0.5, 0.0))
    composed = shift @ turn
    np.testing.assert_allclose(h.transformed(composed).points, both.points, atol=1e-5)
    # Generated hair transforms too, and stays a Hair.
    assert type(small_hair.transformed(shift)) is hs.Hair


def test_figures_of_read_hair(small_hair, small_head, written):
    h = hs.read_hair(written / "small.hair", target_units=small_head)
    lengths = h.lengths.astype(np.float64)
    s = hs.length_statistics(h)
    assert s.count == h.strand_count
    assert s.mean == pytest.approx(lengths.mean(), rel=1e-12)
    assert s.min == lengths.min() and s.max == lengths.max()
    hist = hs.length_histogram(h, 0.0, 40.0, bins=8)
    assert hist.counts.sum() + hist.below + hist.above == h.strand_count
    assert hs.length_statistics(h, slice(0, 10)).count == 10
    # Roots on the head they were generated on: every root on the scalp, on the triangle the
    # generator drew it on (the same triangles as the style's own figure).
    roots = hs.root_density_map(h, small_head)
    assert roots.roots == h.strand_count and len(roots.off_scalp_strands) == 0
    assert roots.max_root_distance < 1e-5
    assert roots.triangle_roots.sum() == h.strand_count
    # Moved 50 cm away from the head, every root is off the scalp.
    away = hs.root_density_map(h.transformed(hs.SimilarityTransform(translation=(0, 0, 50.0))),
                               small_head)
    assert len(away.off_scalp_strands) == h.strand_count
    # Imported hair has no key strands: relative lengths do not exist.
    with pytest.raises(hs.InvalidInputError) as e:
        hs.relative_length_statistics(h)
    assert "key" in str(e.value)


# --- errors ------------------------------------------------------------------------------------

def test_a_broken_hair_file_is_a_format_error_naming_the_file(written, tmp_path):
    broken = tmp_path / "broken.hair"
    broken.write_bytes((written / "small.hair").read_bytes()[:200])  # truncated
    with pytest.raises(hs.FormatError) as e:
        hs.read_hair(broken)
    assert issubclass(hs.FormatError, hs.IOError)
    assert str(e.value).startswith(str(broken))
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nl 1 7\n")
    with pytest.raises(hs.FormatError) as e:
        hs.read_hair(bad)
    assert str(bad) in str(e.value) and ":3" in str(e.value)  # names the line
    header = bytearray(b"HAIR" + struct.pack("<II", 1, 2) + bytes(116))
    wrong = tmp_path / "flags.hair"
    wrong.write_bytes(bytes(header))
    with pytest.raises(hs.FormatError) as e:
        hs.read_hair(wrong)
    assert str(wrong) in str(e.value)


def test_missing_files_and_unknown_formats(tmp_path):
    with pytest.raises(hs.IOError) as e:
        hs.read_hair(tmp_path / "nowhere.hair")
    assert str(tmp_path / "nowhere.hair") in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.read_hair(tmp_path / "hair.abc")
    assert "hair.abc" in str(e.value)
    assert hs.hair_file_format("x.tfx") == "TressFX"


def test_bad_transforms_and_units_are_refused(small_hair):
    with pytest.raises(hs.InvalidInputError) as e:
        hs.SimilarityTransform(0.0)
    assert "scale" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.SimilarityTransform(rotation=(2.0, 0.0, 0.0, 0.0))
    assert "rotation" in str(e.value)
    with pytest.raises(hs.InvalidInputError):
        hs.unit_conversion("furlong", "cm")
    with pytest.raises(TypeError):
        hs.read_hair("x.hair", target_units=3)


def test_writing_hair_without_a_unit_needs_one(written, tmp_path):
    h = hs.read_hair(written / "small.hair")
    with pytest.raises(hs.InvalidInputError) as e:
        h.write(tmp_path / "x.usda")
    assert "units=" in str(e.value)
    h.write(tmp_path / "x.usda", units="cm")
    np.testing.assert_array_equal(hs.read_hair(tmp_path / "x.usda").points, h.points)
