"""Fixtures of the hairstudio tests (run by ctest as python.pytest, see tests/CMakeLists.txt).

ctest puts the built module on PYTHONPATH and names the hairgen binary in $HAIRGEN.
"""

import os

import pytest

import hairstudio as hs


@pytest.fixture(scope="session")
def head():
    """The built-in head (immutable, so shared by every test)."""
    return hs.Head.load(hs.default_head_path())


@pytest.fixture(scope="session")
def smooth_style_pristine():
    return hs.Style.load(hs.demo_style_path("smooth_medium"))


@pytest.fixture
def smooth(smooth_style_pristine):
    """A fresh copy of the smooth demo style, free to edit."""
    return smooth_style_pristine.copy()


@pytest.fixture(scope="session")
def smooth_hair(smooth_style_pristine, head):
    """The smooth demo style generated once, in full."""
    return hs.generate(smooth_style_pristine, head)


@pytest.fixture(scope="session")
def hairgen():
    path = os.environ.get("HAIRGEN")
    if not path or not os.path.exists(path):
        pytest.skip("HAIRGEN does not name the hairgen binary (ctest sets it)")
    return os.path.abspath(path)
