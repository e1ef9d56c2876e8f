"""Every file the module writes carries the provenance record hairgen writes with the same file
(docs/experiments.md), so that `hairgen reproduce` writes it again bit for bit; files of strands
or documents that no hairgen command makes carry none, and provenance=True says why."""

import hashlib
import json

import pytest

import hairstudio as hs

from conftest import run_hairgen


def reproduce(hairgen, folder, name):
    """`hairgen reproduce NAME --out again/NAME` in `folder`; the bytes must be the same."""
    (folder / "again").mkdir(exist_ok=True)
    run_hairgen(hairgen, "reproduce", name, "--out", f"again/{name}", cwd=folder)
    assert (folder / "again" / name).read_bytes() == (folder / name).read_bytes(), name
    sidecar = folder / f"{name}.provenance.json"
    if sidecar.exists():
        assert (folder / "again" / f"{name}.provenance.json").read_bytes() == sidecar.read_bytes()


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """tmp_path/py as the working directory, so that files are named relatively, as on a command
    line."""
    py = tmp_path / "py"
    py.mkdir()
    monkeypatch.chdir(py)
    return py


def test_generated_hair_equals_hairgen_generate_byte_for_byte(
        small_style_path, small_style_pristine, small_head, hairgen, tmp_path, in_tmp):
    cli = tmp_path / "cli"
    cli.mkdir()
    hair = hs.generate(small_style_pristine, small_head, seed=5, fraction=0.5, threads=1)
    for name in ("h.hair", "h.obj", "h.usda"):
        run_hairgen(hairgen, "generate", "--style", small_style_path, "--out", name, "--seed", 5,
                    "--preview", 0.5, "--threads", 1, cwd=cli)
        hair.write(name)
        assert (in_tmp / name).read_bytes() == (cli / name).read_bytes(), name
    assert (in_tmp / "h.hair.provenance.json").read_bytes() == \
        (cli / "h.hair.provenance.json").read_bytes()
    record = json.loads(hs.read_provenance("h.obj"))
    assert record["output"] == {"kind": "hair", "format": "obj"}
    assert record["seeds"]["override"] == 5 and record["parameters"]["preview"] == 0.5
    with open(small_style_path, "rb") as f:
        assert record["inputs"]["style"]["sha256"] == hashlib.sha256(f.read()).hexdigest()
    for name in ("h.hair", "h.obj", "h.usda"):
        reproduce(hairgen, in_tmp, name)


def test_the_other_layouts_equal_hairgen_generate_byte_for_byte(
        small_style_path, small_style_pristine, small_head, hairgen, tmp_path, in_tmp):
    cli = tmp_path / "cli"
    cli.mkdir()
    hair = hs.generate(small_style_pristine, small_head, seed=5, threads=1)
    for name, option, value in (("p.obj", "--obj-lines", "polylines"),
                                ("g.usda", "--usd-wisp-groups", "primvar")):
        run_hairgen(hairgen, "generate", "--style", small_style_path, "--out", name, "--seed", 5,
                    "--threads", 1, option, value, cwd=cli)
        hair.write(name, **{option[2:].replace("-", "_"): value})
        assert (in_tmp / name).read_bytes() == (cli / name).read_bytes(), name
        record = json.loads(hs.read_provenance(name))
        assert list(record["parameters"]["export"].values()) == [value]
        reproduce(hairgen, in_tmp, name)


def test_summary_and_key_strands_carry_records_hairgen_reproduces(
        small_style_pristine, small_head, hairgen, in_tmp):
    hair = hs.generate(small_style_pristine, small_head)
    hair.write_summary("s.json")
    hair.write_summary("s.csv")
    assert json.loads(hs.read_provenance("s.json"))["output"]["kind"] == "summary"
    assert (in_tmp / "s.csv.provenance.json").exists()
    keys = hs.key_strands(small_style_pristine, small_head)
    keys.write("k.obj")
    assert json.loads(hs.read_provenance("k.obj"))["output"]["kind"] == "keys"
    for name in ("s.json", "s.csv", "k.obj"):
        reproduce(hairgen, in_tmp, name)
    with pytest.raises(hs.InvalidInputError) as e:
        keys.write_summary("k.json", provenance=True)
    assert "key strands" in str(e.value)


def test_statistics_carry_the_record_of_hairgen_stats(
        small_style_path, small_style_pristine, small_head, hairgen, tmp_path, in_tmp):
    cli = tmp_path / "cli"
    cli.mkdir()
    hair = hs.generate(small_style_pristine, small_head, seed=7, threads=1)
    stats = hs.style_statistics(small_style_pristine, small_head, hair, bins=12)
    for name in ("st.json", "st.csv"):
        run_hairgen(hairgen, "stats", "--style", small_style_path, "--out", name, "--seed", 7,
                    "--bins", 12, "--threads", 1, cwd=cli)
        stats.write(name)
        assert (in_tmp / name).read_bytes() == (cli / name).read_bytes(), name
        assert hs.read_provenance(name) == hs.hairgen_stats_record(
            small_style_pristine, small_head, name, bins=12, seed=7, threads=1)
        reproduce(hairgen, in_tmp, name)
    assert (in_tmp / "st.csv.provenance.json").read_bytes() == \
        (cli / "st.csv.provenance.json").read_bytes()
    # Hair.statistics is the same bundle, with the same record.
    hair.statistics(small_style_pristine, small_head, bins=12).write("again.json")
    assert json.loads(hs.read_provenance("again.json"))["parameters"]["statistics"]["bins"] == 12


def test_comparisons_carry_the_record_of_hairgen_compare(
        small_style_pristine, small_head, hairgen, in_tmp):
    hs.generate(small_style_pristine, small_head, seed=3).write("ref.obj")
    a = hs.generate(small_style_pristine, small_head, fraction=0.5)
    b = hs.read_hair("ref.obj", target_units=small_head,
                     transform=hs.SimilarityTransform(translation=(0.02, 0.0, 0.0)))
    c = hs.compare(a, b, small_head, samples=4, threads=1)
    for name in ("c.json", "c.csv"):
        c.write(name)
        record = json.loads(hs.read_provenance(name))
        assert record["output"]["kind"] == "compare"
        assert record["inputs"]["a"]["kind"] == "style" and record["inputs"]["a"]["preview"] == 0.5
        assert record["inputs"]["b"]["transform"]["translation"] == [0.02, 0.0, 0.0]
        assert record["parameters"]["compare"]["samples"] == 4
        reproduce(hairgen, in_tmp, name)
    # The record is what provenance_record gives for that --out.
    assert hs.read_provenance("c.csv") == c.provenance_record("c.csv")


def test_what_hairgen_cannot_make_carries_no_record_and_says_why(
        small_style, small_head, tmp_path):
    small_style.seed = 99  # edited since it was loaded: the file no longer describes it
    hair = hs.generate(small_style, small_head, fraction=0.2)
    hair.write(tmp_path / "edited.obj")
    with pytest.raises(hs.IOError):
        hs.read_provenance(tmp_path / "edited.obj")
    with pytest.raises(hs.InvalidInputError) as e:
        hair.write(tmp_path / "edited2.obj", provenance=True)
    assert "edited since it was loaded" in str(e.value)
    assert not (tmp_path / "edited2.obj").exists()
    stats = hs.style_statistics(small_style, small_head, hair)
    stats.write(tmp_path / "edited.csv")
    assert not (tmp_path / "edited.csv.provenance.json").exists()
    with pytest.raises(hs.InvalidInputError) as e:
        stats.write(tmp_path / "edited2.json", provenance=True)
    assert "edited since it was loaded" in str(e.value)


def test_moved_wisp_and_read_strands_carry_no_record(small_style_pristine, small_head, tmp_path):
    hair = hs.generate(small_style_pristine, small_head, fraction=0.2)
    moved = hair.transformed(hs.SimilarityTransform(translation=(1.0, 0.0, 0.0)))
    with pytest.raises(hs.InvalidInputError) as e:
        moved.write(tmp_path / "moved.obj", provenance=True)
    assert "transformed" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hair.write(tmp_path / "mm.usda", units="mm", provenance=True)
    assert "head's units" in str(e.value)
    wisp = hs.generate_wisp(small_style_pristine, 101, small_head)
    with pytest.raises(hs.InvalidInputError) as e:
        wisp.write(tmp_path / "wisp.obj", provenance=True)
    assert "generate_wisp" in str(e.value)
    hair.write(tmp_path / "plain.obj", provenance=False)
    with pytest.raises(hs.IOError):
        hs.read_provenance(tmp_path / "plain.obj")
    read = hs.read_hair(tmp_path / "plain.obj")
    with pytest.raises(hs.InvalidInputError) as e:
        read.write(tmp_path / "read.obj", provenance=True)
    assert "read" in str(e.value)
    # A comparison on a head built in memory cannot name its head.
    memory = hs.Head(small_head.vertices, small_head.triangles)
    c = hs.compare(hair, hair, memory, samples=4)
    with pytest.raises(hs.InvalidInputError) as e:
        c.write(tmp_path / "c.json", provenance=True)
    assert "head" in str(e.value)
    with pytest.raises(hs.InvalidInputError):
        c.provenance_record("c.json")
