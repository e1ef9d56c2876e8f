"""hairstudio.Style: loading, saving, the wisp list, and edits validated as libhair validates."""

import copy
import json
import math

import numpy as np
import pytest

import hairstudio as hs


# --- documents ---------------------------------------------------------------------------------

def test_demo_style_loads_with_its_wisps(smooth):
    assert smooth.name == "smooth_medium"
    assert smooth.seed == 1
    assert (smooth.units, smooth.cm_per_unit) == ("cm", 1.0)
    assert smooth.head_path == "../mannequin_head.obj"
    assert len(smooth.head_sha256) == 64
    assert len(smooth.wisps) == 394
    assert smooth.scalp.dtype == np.uint32 and len(smooth.scalp) == 6176


def test_serialising_gives_back_the_file_byte_for_byte(smooth):
    with open(hs.demo_style_path("smooth_medium"), encoding="utf-8") as f:
        assert smooth.to_json() == f.read()
    assert hs.Style.parse(smooth.to_json()) == smooth


def test_save_and_load_round_trip_keeps_every_edit(smooth, tmp_path):
    w = smooth.wisps.by_id(12)
    w.params.density = 97.5
    w.params.parameterization = "uniform"
    w.seed = 2**64 - 1
    w.name = "fringe"
    w.colour = (0.25, 0.5, 0.75)
    points = w.control_points.copy()
    points[-1] += [0.125, -0.5, 0.25]
    w.control_points = points
    smooth.seed = 123456789
    smooth.name = "edited"

    path = tmp_path / "edited.json"
    smooth.save(path)
    back = hs.Style.load(path)
    assert back == smooth
    assert back.source_path == str(path)
    b = back.wisps.by_id(12)
    assert b.params.density == 97.5 and b.params.parameterization == "uniform"
    assert b.seed == 2**64 - 1 and b.name == "fringe"
    assert b.colour == (0.25, 0.5, 0.75)
    np.testing.assert_array_equal(b.control_points, points)
    assert back.seed == 123456789 and back.name == "edited"
    assert back != hs.Style.load(hs.demo_style_path("smooth_medium"))


def test_copy_is_independent(smooth):
    other = smooth.copy()
    assert other == smooth
    other.wisps[0].params.density = 10
    assert smooth.wisps[0].params.density == 160
    assert other != smooth
    assert copy.deepcopy(smooth) == smooth


def test_invalid_documents_raise_document_error_naming_the_json_path(smooth):
    doc = json.loads(smooth.to_json())
    doc["wisps"][3]["params"] = {"density": -5}
    with pytest.raises(hs.DocumentError) as e:
        hs.Style.parse(json.dumps(doc), "bad.json")
    assert isinstance(e.value, ValueError) and isinstance(e.value, hs.IOError)
    assert str(e.value).startswith('bad.json: wisps[3] (id 3 "wisp 3").params.density: ')
    assert "got -5" in str(e.value)

    with pytest.raises(hs.DocumentError) as e:
        hs.Style.parse("{}")
    assert "format" in str(e.value)


def test_a_missing_style_file_is_an_io_error(tmp_path):
    with pytest.raises(hs.IOError) as e:
        hs.Style.load(tmp_path / "none.json")
    assert "none.json" in str(e.value)


def test_validate_refuses_a_head_in_other_units(smooth):
    mm = hs.Head.load(hs.default_head_path(), units="mm")
    with pytest.raises(hs.DocumentError) as e:
        smooth.validate(mm)
    assert str(e.value).startswith("head.units: ")
    assert '"mm"' in str(e.value)


def test_load_head_resolves_the_style_relative_head_path(smooth, head):
    h = smooth.load_head()
    assert h.content_hash == head.content_hash == smooth.head_sha256
    assert h.units == "cm"
    smooth.validate(h)


def test_load_head_of_a_style_whose_head_moved_names_the_style_and_the_path_tried(smooth, tmp_path):
    # The demo's "../mannequin_head.obj" from a copy in another folder leads nowhere.
    (tmp_path / "styles").mkdir()
    copied = tmp_path / "styles" / "copy.json"
    smooth.save(copied)
    with pytest.raises(hs.IOError) as e:
        hs.Style.load(copied).load_head()
    tried = tmp_path / "mannequin_head.obj"
    assert str(e.value) == (f"{copied}: its head {tried} was not found "
                            "(moved, renamed or deleted?)")


# --- the wisp list -----------------------------------------------------------------------------

def test_wisps_are_list_like_and_found_by_id(smooth):
    ids = smooth.wisps.ids
    assert ids == [w.id for w in smooth.wisps]
    assert ids == list(range(394))  # the demo's ids are 0..393 in order
    assert smooth.wisps[-1].id == ids[-1]
    assert smooth.wisps.by_id(200).id == 200
    assert 200 in smooth.wisps and 9999 not in smooth.wisps
    with pytest.raises(IndexError):
        smooth.wisps[394]
    with pytest.raises(KeyError):
        smooth.wisps.by_id(9999)


def test_a_wisp_proxy_follows_its_wisp_and_fails_once_it_is_deleted(smooth):
    w = smooth.wisps.by_id(7)
    smooth.delete_wisp(6)
    assert smooth.wisps[6].id == 7 and w.id == 7
    smooth.delete_wisp(7)
    with pytest.raises(KeyError):
        w.name
    with pytest.raises(hs.InvalidInputError) as e:
        smooth.delete_wisp(7)
    assert str(e.value) == "no wisp with id 7"


def test_wisp_fields(smooth):
    w = smooth.wisps.by_id(5)
    assert w.name == "wisp 5"
    assert w.triangles.dtype == np.uint32 and w.triangles[0] == 1435
    assert not w.triangles.flags.writeable
    cps = w.control_points
    assert cps.shape == (16, 3) and cps.dtype == np.float64
    assert w.frame_rotations.shape == (16, 4)
    np.testing.assert_allclose(np.linalg.norm(w.frame_rotations, axis=1), 1.0, rtol=1e-12)


# --- parameters --------------------------------------------------------------------------------

SHAPE_OFF = {
    "curl": {"enabled": False, "radius": 0.4, "pitch": 1.2, "phase": "random"},
    "wave": {"enabled": False, "amplitude": 0.5, "wavelength": 4.0, "phase": "shared"},
    "twist": {"enabled": False, "turns_per_cm": 0.1},
    "clump": {"enabled": False, "strength": 0.5, "start": 0.3, "exponent": 1.0},
    "frizz": {"enabled": False, "amplitude": 0.1, "frequency": 1.0},
}


def test_params_read_the_documented_values(smooth):
    p = smooth.wisps[0].params
    assert p.to_dict() == {
        "density": 160.0, "length_sd": 0.015, "max_offset": 0.2, "offset_growth": 0.01,
        "shape_variation": 0.0, "samples_per_segment": 4, "parameterization": "centripetal",
        "root_sampling": "uniform", **SHAPE_OFF,
    }


def test_shape_operators_are_set_by_dicts_of_the_keys_that_change(smooth):
    p = smooth.wisps.by_id(3).params
    p.curl = {"enabled": True, "radius": 0.6}
    assert p.curl == {"enabled": True, "radius": 0.6, "pitch": 1.2, "phase": "random"}
    p.update(clump={"enabled": True, "strength": 0.9}, wave={"phase": "random"})
    assert p.clump["strength"] == 0.9 and p.clump["enabled"]
    assert p.wave == {"enabled": False, "amplitude": 0.5, "wavelength": 4.0, "phase": "random"}
    assert smooth.wisps.by_id(4).params.curl == SHAPE_OFF["curl"]
    assert '"curl"' in smooth.to_json()  # written to the style file


def test_a_shape_operator_set_from_python_shapes_the_generated_wisp(smooth, head):
    straight = hs.generate_wisp(smooth, 3, head)
    smooth.wisps.by_id(3).params.curl = {"enabled": True, "radius": 0.5, "pitch": 1.0}
    curled = hs.generate_wisp(smooth, 3, head)
    assert curled.strand_count == straight.strand_count  # the same roots and lengths drawn
    assert not np.array_equal(curled.points[:100], straight.points[:100])


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("clump", {"strength": 1.5}, "clump.strength"),
        ("curl", {"radius": -1}, "curl.radius"),
        ("curl", {"phase": "sometimes"}, 'curl.phase: must be "random" or "shared"'),
        ("twist", {"turns": 1}, 'twist: unknown key "turns" (expected enabled, turns_per_cm)'),
    ],
)
def test_absurd_shape_operators_raise_naming_the_operator_and_change_nothing(smooth, field, value,
                                                                              message):
    p = smooth.wisps.by_id(3).params
    before = p.to_dict()
    with pytest.raises(hs.InvalidInputError) as e:
        setattr(p, field, value)
    assert message in str(e.value) and str(e.value).startswith('wisp 3 "wisp 3"')
    assert p.to_dict() == before


def test_shape_operators_of_the_wrong_type_raise_type_error(smooth):
    p = smooth.wisps.by_id(3).params
    with pytest.raises(TypeError, match=r"curl: must be a dict"):
        p.curl = True
    with pytest.raises(TypeError, match=r"curl\.enabled: must be True or False"):
        p.curl = {"enabled": 1}


def test_params_write_through_to_the_style(smooth):
    p = smooth.wisps.by_id(3).params
    p.density = 42
    p.length_sd = 0.5
    p.max_offset = 0.3
    p.offset_growth = 0.02
    p.shape_variation = 0.01
    p.samples_per_segment = 8
    p.parameterization = "uniform"
    p.root_sampling = "blue_noise"
    again = smooth.wisps.by_id(3).params.to_dict()
    assert again == {
        "density": 42.0, "length_sd": 0.5, "max_offset": 0.3, "offset_growth": 0.02,
        "shape_variation": 0.01, "samples_per_segment": 8, "parameterization": "uniform",
        "root_sampling": "blue_noise", **SHAPE_OFF,
    }
    assert smooth.wisps.by_id(4).params.density == 160.0


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("density", 5000, "density: must be a number in [0, 2000], got 5000"),
        ("density", -1, "density: must be a number in [0, 2000], got -1"),
        ("density", math.nan, "density: must be a number in [0, 2000], got NaN"),
        ("length_sd", 1.5, "length_sd: must be a number in [0, 1], got 1.5"),
        ("max_offset", -0.1, "max_offset: must be a number in [0, 1e+09], got -0.1"),
        ("offset_growth", math.inf, "offset_growth: must be a number in [0, 1e+09], got inf"),
        ("shape_variation", -2, "shape_variation: must be a number in [0, 1e+09], got -2"),
        ("samples_per_segment", 0, "samples_per_segment: must be an integer in [1, 64], got 0"),
        ("samples_per_segment", 65, "samples_per_segment: must be an integer in [1, 64], got 65"),
        ("parameterization", "linear",
         'parameterization: must be "uniform" or "centripetal", got "linear"'),
        ("root_sampling", "poisson",
         'root_sampling: must be "uniform" or "blue_noise", got "poisson"'),
    ],
)
def test_absurd_params_raise_with_libhairs_message_and_change_nothing(smooth, field, value, message):
    p = smooth.wisps.by_id(3).params
    before = p.to_dict()
    with pytest.raises(hs.InvalidInputError) as e:
        setattr(p, field, value)
    assert str(e.value) == 'wisp 3 "wisp 3".' + message
    assert p.to_dict() == before


def test_params_of_the_wrong_type_raise_type_error_naming_the_field(smooth):
    p = smooth.wisps.by_id(3).params
    with pytest.raises(TypeError, match=r'wisp 3 "wisp 3"\.density: must be a number'):
        p.density = "dense"
    with pytest.raises(TypeError, match="samples_per_segment: must be an integer"):
        p.samples_per_segment = 4.5
    with pytest.raises(TypeError, match="parameterization: must be a string"):
        p.parameterization = 1


def test_update_is_all_or_nothing(smooth):
    p = smooth.wisps.by_id(3).params
    with pytest.raises(hs.InvalidInputError, match="length_sd"):
        p.update(density=100, length_sd=7)
    assert p.density == 160
    p.update(density=100, length_sd=0.1)
    assert (p.density, p.length_sd) == (100, 0.1)
    with pytest.raises(hs.InvalidInputError, match='unknown parameter "denisty"'):
        p.update(denisty=1)


def test_params_can_be_assigned_from_another_wisp_or_a_dict(smooth):
    a, b = smooth.wisps.by_id(1), smooth.wisps.by_id(2)
    a.params.update(density=50, samples_per_segment=2)
    b.params = a.params
    assert b.params.to_dict() == a.params.to_dict()
    b.params = {"density": 70}
    assert b.params.density == 70 and b.params.samples_per_segment == 2
    with pytest.raises(hs.InvalidInputError, match=r'wisp 2 "wisp 2"\.density'):
        b.params = {"density": 1e6}
    assert b.params.density == 70


# --- key strands, colour, seeds ----------------------------------------------------------------

def test_control_points_read_as_a_read_only_copy(smooth):
    w = smooth.wisps.by_id(5)
    cps = w.control_points
    assert not cps.flags.writeable
    with pytest.raises(ValueError):
        cps[1, 0] = 0.0


def test_control_points_written_as_an_array(smooth):
    w = smooth.wisps.by_id(5)
    old = w.control_points
    rotations = w.frame_rotations
    shorter = old[:5] + np.array([0.0, 0.0, 0.0])
    shorter[1:] += [0.0, 0.25, 0.0]
    w.control_points = shorter
    np.testing.assert_array_equal(w.control_points, shorter)
    np.testing.assert_array_equal(w.frame_rotations, rotations[:5])
    longer = np.vstack([shorter, shorter[-1] + [0.0, -1.0, 0.0]])
    w.control_points = longer.tolist()  # any array-like
    assert len(w.control_points) == 6
    np.testing.assert_array_equal(w.frame_rotations[5], [1.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda c: c + 1.0, "control_points[0]: cannot move control point 0, the root"),
        (lambda c: c[:, :2], "control_points: must be an array of shape (n, 3), got shape (16, 2)"),
        (lambda c: c[:1], "control_points: must have at least 2 control points, got 1"),
        (lambda c: np.vstack([c[:3], c[2:3]]),
         "control_points[3]: must differ from the previous control point's position"),
        (lambda c: np.vstack([c[:2], [[np.nan, 0, 0]]]),
         "control_points[2]: position has a non-finite coordinate"),
        (lambda c: np.vstack([c[:2], [[2e9, 0, 0]]]),
         "control_points[2]: position is beyond 1e9 head units"),
    ],
)
def test_bad_control_points_are_refused_naming_the_index(smooth, make, message):
    w = smooth.wisps.by_id(5)
    before = w.control_points
    with pytest.raises(hs.InvalidInputError) as e:
        w.control_points = make(before)
    assert str(e.value).startswith('wisp 5 "wisp 5".' + message)
    np.testing.assert_array_equal(w.control_points, before)


def test_control_point_edits_through_libhair(smooth):
    w = smooth.wisps.by_id(5)
    cps = w.control_points
    w.add_control_point(cps[-1] + [0, -1, 0])
    assert len(w.control_points) == 17
    w.insert_control_point(1, (cps[0] + cps[1]) / 2)
    np.testing.assert_array_equal(w.control_points[1], (cps[0] + cps[1]) / 2)
    w.move_control_point(2, cps[1] + [0.5, 0, 0])
    w.delete_control_point(3)
    assert len(w.control_points) == 17
    with pytest.raises(hs.InvalidInputError) as e:
        w.delete_control_point(0)
    assert "cannot delete control point 0, the root" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        w.move_control_point(40, (0, 0, 0))
    assert "control point 40 does not exist" in str(e.value)
    with pytest.raises(hs.InvalidInputError, match="3 numbers"):
        w.add_control_point((1, 2))


def test_colour_is_validated(smooth):
    w = smooth.wisps.by_id(5)
    w.colour = (0.1, 0.2, 0.3)
    assert w.colour == pytest.approx((0.1, 0.2, 0.3), abs=1e-7)  # stored as float32
    with pytest.raises(hs.InvalidInputError) as e:
        w.colour = (0.1, 1.5, 0.3)
    assert str(e.value) == 'wisp 5 "wisp 5".colour[1]: must be a number in [0, 1], got 1.5'


def test_seeds_are_unsigned_64_bit(smooth):
    smooth.seed = 2**64 - 1
    assert smooth.seed == 2**64 - 1
    with pytest.raises(TypeError):
        smooth.seed = -1
    with pytest.raises(TypeError):
        smooth.wisps[0].seed = 2**64


# --- new styles --------------------------------------------------------------------------------

def test_a_new_style_with_a_wisp_made_from_python(head):
    style = hs.Style.new(head, "mine")
    assert len(style.wisps) == 0 and style.units == "cm"
    tris = [int(t) for t in head.scalp_triangles[100:110]]
    w = style.create_wisp(head, tris, "crown")
    assert (w.id, w.name) == (0, "crown")
    np.testing.assert_array_equal(w.triangles, tris)
    assert len(w.control_points) == 4  # the style's defaults
    with pytest.raises(hs.InvalidInputError, match="is not on the scalp"):
        style.create_wisp(head, [int(np.setdiff1d(np.arange(head.triangle_count), head.scalp_triangles)[0])])
