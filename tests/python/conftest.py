"""Fixtures of the hairstudio tests (run by ctest as python.pytest, see tests/CMakeLists.txt).

ctest puts the built module on PYTHONPATH and names the hairgen binary in $HAIRGEN.
"""

import os
import subprocess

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


SMALL_STYLE = os.path.join(os.path.dirname(__file__), os.pardir, "hairgen", "sweep_style.json")


@pytest.fixture(scope="session")
def small_style_path():
    """tests/hairgen/sweep_style.json: three wisps (ids 100-102) of the smooth demo style, about
    500 strands, on the built-in head (named relative to the file), so every figure takes
    milliseconds in a Debug build."""
    return os.path.normpath(SMALL_STYLE)


@pytest.fixture(scope="session")
def small_style_pristine(small_style_path):
    return hs.Style.load(small_style_path)


@pytest.fixture
def small_style(small_style_pristine):
    """A fresh copy of the small style, free to edit."""
    return small_style_pristine.copy()


@pytest.fixture(scope="session")
def small_head(small_style_pristine):
    """The head the small style names, loaded as hairgen loads it (same path, same units)."""
    return small_style_pristine.load_head()


@pytest.fixture(scope="session")
def small_hair(small_style_pristine, small_head):
    return hs.generate(small_style_pristine, small_head)


def run_hairgen(hairgen, *args, cwd):
    """Runs hairgen, returning the completed process; fails the test with its output otherwise."""
    p = subprocess.run([hairgen, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert p.returncode == 0, f"hairgen {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
    return p
