"""libhair's typed exceptions arrive as hairstudio's exception classes, with libhair's messages."""

import pytest

import hairstudio as hs


def test_exception_classes_follow_libhair_and_the_builtin_python_ones():
    assert issubclass(hs.InvalidInputError, hs.HairError)
    assert issubclass(hs.InvalidInputError, ValueError)
    assert issubclass(hs.IOError, hs.HairError)
    assert issubclass(hs.IOError, OSError)
    assert issubclass(hs.MeshError, hs.IOError)
    # As in libhair, a document error is an IO error; to Python it is also a ValueError.
    assert issubclass(hs.DocumentError, hs.IOError)
    assert issubclass(hs.DocumentError, ValueError)
    assert not issubclass(hs.InvalidInputError, OSError)
    assert hs.IOError is not OSError


def test_unknown_demo_style_names_the_known_ones():
    with pytest.raises(hs.InvalidInputError) as e:
        hs.demo_style_path("mohawk")
    assert '"mohawk"' in str(e.value)
    assert "curly_short" in str(e.value) and "smooth_medium" in str(e.value)


def test_missing_file_is_an_io_error_naming_it(tmp_path):
    missing = tmp_path / "nowhere.obj"
    with pytest.raises(OSError) as e:
        hs.Head.load(missing)
    assert type(e.value) is hs.IOError
    assert str(missing) in str(e.value)


def test_a_mesh_without_triangles_is_a_mesh_error(tmp_path):
    path = tmp_path / "points.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    with pytest.raises(hs.MeshError) as e:
        hs.Head.load(path)
    assert str(e.value) == f"{path}: no triangles"
