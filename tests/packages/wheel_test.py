#!/usr/bin/env python3
"""The wheel, end to end (ctest packages.wheel, label client; docs/python.md, *Installing
with pip*).

The backend of pyproject.toml (scikit-build-core, pybind11) from PyPI builds the wheel from the
repository, the PEP 517 build that `pip install <repository>` runs: libhair and the module, and
the data; the wheel must hold only the module and the data. It is installed into a fresh venv of
Debian's interpreter (no system site-packages) with numpy from PyPI. Then, from a folder outside
the sources and the build tree, `import hairstudio` must load the venv's module, find the data the
wheel installed, load the default head, generate a wisp of the demo style and give the strands and
figures the build tree gives (115 strands, mean length 7.82209 cm, the numpy views consistent with
each other); once with the newest numpy pip picks (2.x) and once with numpy<2.

Kept between runs, so that a rerun compiles nothing that did not change: the build folder
(--work/build, scikit-build-core's build-dir) and the venv of the backend (--work/backend). The
venv the wheel is installed into is made anew each run. Without a way to PyPI the test is skipped
(exit 77, ctest's SKIP_RETURN_CODE) with the reason.

Usage: wheel_test.py --source REPO --work DIR [--python /usr/bin/python3]
"""

import argparse
import os
import pathlib
import shutil
import subprocess
import sys
import textwrap
import time
import tomllib
import zipfile

SKIP = 77

# What pip prints when it cannot reach the index (offline, no DNS, a proxy refusing).
NETWORK_FAILURES = (
    "Could not fetch URL",
    "NewConnectionError",
    "Failed to establish a new connection",
    "Temporary failure in name resolution",
    "Name or service not known",
    "Network is unreachable",
    "ConnectTimeoutError",
    "ReadTimeoutError",
    "ProxyError",
    "No matching distribution found",
)

# Run by the venv's interpreter in an empty folder. Figures: wisp 100 of smooth_medium at its own
# density (160 /cm^2) and seed 1 has 115 strands of mean length 7.82209002453348 cm, the figures
# of the build tree's module and of hairgen (bit for bit in every build).
CHECK = textwrap.dedent(
    """
    import pathlib, sys
    import numpy as np
    import hairstudio as hs

    prefix = pathlib.Path(sys.prefix).resolve()
    module = pathlib.Path(hs.__file__).resolve()
    site = pathlib.Path(np.__file__).resolve().parent.parent
    assert module.parent == site, f"hairstudio imported from {module}, not the venv's {site}"
    assert hs.data_dir().resolve() == prefix / "share/hairstudio/data", hs.data_dir()

    head = hs.Head.load(hs.default_head_path())
    style = hs.Style.load(hs.demo_style_path("smooth_medium"))
    hair = hs.generate_wisp(style, 100, head)
    assert hair.strand_count == 115, hair.strand_count
    assert hair.seed == 1, hair.seed
    assert hair.points.dtype == np.float32 and hair.points.shape == (hair.point_count, 3)
    assert (hair.wisp_ids == 100).all(), hair.wisp_ids[:10]

    # The views agree with each other: offsets strictly increasing from 0 to the point count,
    # each strand's length the arc length of its points.
    offsets = hair.strand_offsets.astype(np.int64)
    assert offsets.shape == (116,) and offsets[0] == 0 and offsets[-1] == hair.point_count, offsets
    assert (np.diff(offsets) >= 2).all(), offsets[:10]
    p = hair.points.astype(np.float64)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    seg[offsets[1:-1] - 1] = 0.0  # no segment between the last point of one strand and the next
    arc = np.add.reduceat(seg, offsets[:-1])
    np.testing.assert_allclose(hair.lengths, arc, rtol=1e-5)
    mean = float(np.mean(hair.lengths.astype(np.float64)))
    assert abs(mean - 7.82209002453348) < 1e-12, mean

    hist = hs.length_histogram(hair, 7.0, 8.4, bins=7)
    edges = np.asarray(hist.edges)
    np.testing.assert_allclose(edges, np.linspace(7.0, 8.4, 8), rtol=1e-12)
    assert hist.below == 0 and hist.above == 0 and int(np.sum(hist.counts)) == 115, hist.counts
    print(f"numpy {np.__version__}: hairstudio {hs.__version__} from {module}; data {hs.data_dir()}; "
          f"wisp 100: {hair.strand_count} strands, {hair.point_count} points, mean length "
          f"{mean:.4f} cm; histogram {list(map(int, hist.counts))}")
    """
)


def clean_env():
    env = dict(os.environ)
    for name in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP", "VIRTUAL_ENV", "HAIR_STUDIO_DATA"):
        env.pop(name, None)
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    # At most two compile jobs (the machines have two cores), unless the caller says otherwise.
    env.setdefault("CMAKE_BUILD_PARALLEL_LEVEL", "2")
    return env


def run(cmd, env, cwd=None, what=None):
    """Runs cmd, returns its output; fails the test with the output when it fails."""
    result = subprocess.run(cmd, env=env, cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit(f"FAILED ({what or cmd[0]}, exit {result.returncode}): {' '.join(map(str, cmd))}\n"
                 f"{result.stdout}")
    return result.stdout


def pip_install_or_skip(pip, args, env, what):
    """pip install ARGS from PyPI; a failure to reach the index skips the test."""
    cmd = [pip, "install", "--timeout", "20", "--retries", "2", *args]
    result = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    if result.returncode == 0:
        return result.stdout
    if any(marker in result.stdout for marker in NETWORK_FAILURES):
        print(result.stdout)
        print(f"SKIPPED: pip cannot install {what} from PyPI (no network to the package index?): "
              "the wheel test needs scikit-build-core, pybind11 and numpy from there")
        sys.exit(SKIP)
    sys.exit(f"FAILED (pip install {what}, exit {result.returncode}): {' '.join(cmd)}\n"
             f"{result.stdout}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True, type=pathlib.Path)
    parser.add_argument("--work", required=True, type=pathlib.Path)
    parser.add_argument("--python", default="/usr/bin/python3")
    args = parser.parse_args()
    source = args.source.resolve()
    work = args.work.resolve()
    backend = work / "backend"
    build = work / "build"
    dist = work / "dist"
    venv = work / "venv"
    elsewhere = work / "elsewhere"
    env = clean_env()
    timings = []
    start = time.monotonic()

    def lap(name, t0):
        timings.append(f"{name} {time.monotonic() - t0:.1f} s")

    # The backend of pyproject.toml's build-system.requires, in a venv kept between runs (made
    # anew when the requirements change). pip's own isolated build environment, or a backend
    # installed anew, would put pybind11's headers at a new path or with new times at every
    # run, and ninja would recompile the module's sources each time.
    with open(source / "pyproject.toml", "rb") as f:
        requires = tomllib.load(f)["build-system"]["requires"]
    t0 = time.monotonic()
    stamp = backend / "requires.txt"
    wanted = "\n".join(requires) + "\n"
    if not stamp.exists() or stamp.read_text() != wanted:
        run([args.python, "-m", "venv", "--clear", str(backend)], env, what="backend venv")
        pip_install_or_skip(str(backend / "bin" / "pip"), requires, env,
                            "the build backend " + " ".join(requires))
        stamp.write_text(wanted)
    lap("backend", t0)

    # The wheel: the PEP 517 build `pip install <repository>` does, into dist/.
    t0 = time.monotonic()
    shutil.rmtree(dist, ignore_errors=True)
    run([str(backend / "bin" / "pip"), "wheel", "--no-deps", "--no-build-isolation",
         f"--config-settings=build-dir={build}", "--wheel-dir", str(dist), str(source)], env,
        what="pip wheel")
    wheels = sorted(dist.glob("hairstudio-*.whl"))
    if len(wheels) != 1:
        sys.exit(f"FAILED: pip wheel made {[w.name for w in wheels]} in {dist}")
    wheel = wheels[0]
    lap("build", t0)
    # Only the module and the data: no programs, headers or libraries of libhair.
    with zipfile.ZipFile(wheel) as z:
        names = [n for n in z.namelist() if ".dist-info/" not in n]
    data = "hairstudio-{}.data/data/share/hairstudio/data/".format(wheel.name.split("-")[1])
    modules = [n for n in names if n.startswith("hairstudio.") and n.endswith(".so")]
    others = [n for n in names if n not in modules and not n.startswith(data)]
    expected = [data + "mannequin_head.obj", data + "mannequin_head.scalp.txt",
                data + "styles/smooth_medium.json", data + "styles/curly_short.json"]
    missing = [n for n in expected if n not in names]
    if len(modules) != 1 or others or missing:
        sys.exit(f"FAILED: {wheel.name} holds {names}: module {modules}, missing {missing}, "
                 f"unexpected {others}")
    print(f"{wheel.name}: {wheel.stat().st_size} bytes, {len(names)} files")

    # A fresh venv of Debian's interpreter, without its system packages, and the wheel in it
    # with numpy from PyPI.
    t0 = time.monotonic()
    run([args.python, "-m", "venv", "--clear", str(venv)], env, what="venv")
    py = str(venv / "bin" / "python")
    pip = str(venv / "bin" / "pip")
    out = run([py, "-c", "import sys; print(sys.prefix != sys.base_prefix, sys.path)"], env)
    if not out.startswith("True") or "dist-packages" in out:
        sys.exit(f"FAILED: {venv} is not an isolated venv: {out}")
    out = pip_install_or_skip(pip, [str(wheel)], env, "the wheel (and numpy)")
    if "Successfully installed" not in out or "hairstudio-" not in out:
        sys.exit(f"FAILED: pip did not install {wheel.name}:\n{out}")
    lap("venv + pip install", t0)

    shutil.rmtree(elsewhere, ignore_errors=True)
    elsewhere.mkdir(parents=True)
    t0 = time.monotonic()
    first = run([py, "-c", CHECK], env, cwd=elsewhere, what="import with the newest numpy")
    print(first, end="")
    lap("check", t0)

    t0 = time.monotonic()
    pip_install_or_skip(pip, ["numpy<2"], env, "numpy<2")
    second = run([py, "-c", CHECK], env, cwd=elsewhere, what="import with numpy<2")
    print(second, end="")
    lap("numpy<2 + check", t0)
    majors = {line.split()[1].split(".")[0] for line in (first, second)}
    if majors != {"1", "2"}:
        sys.exit(f"FAILED: expected one numpy 1.x and one 2.x run, got {first}{second}")

    print(f"wheel test: {time.monotonic() - start:.1f} s ({', '.join(timings)})")


if __name__ == "__main__":
    main()
