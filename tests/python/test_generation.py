"""hairstudio.generate and hairstudio.Hair: the same strands as libhair and hairgen, bit for bit,
handed to numpy without copying."""

import gc
import json
import subprocess
import threading
import time

import numpy as np
import pytest

import hairstudio as hs

ARRAYS = ("points", "strand_offsets", "lengths", "wisp_ids")


def assert_same_hair(a, b):
    for name in ARRAYS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert [(r.id, r.first_strand, r.strand_count) for r in a.wisps] == \
           [(r.id, r.first_strand, r.strand_count) for r in b.wisps]


# --- what is generated -------------------------------------------------------------------------

def test_demo_style_gives_the_documented_strand_count(smooth_hair):
    # data/README.md: 394 wisps, 94,446 strands, 4.22 M points.
    assert len(smooth_hair.wisps) == 394
    assert smooth_hair.strand_count == len(smooth_hair) == 94446
    assert smooth_hair.point_count == 4219540  # 4219853 before the style kept its hair out of the head


def test_same_summary_and_same_bytes_as_hairgen(smooth_hair, hairgen, tmp_path):
    subprocess.run([hairgen, "generate", "--style", hs.demo_style_path("smooth_medium"),
                    "--out", "cli.hair", "--stats", "cli.json", "--threads", "2"],
                   cwd=tmp_path, check=True, capture_output=True)
    with open(tmp_path / "cli.json", encoding="utf-8") as f:
        cli = json.load(f)
    assert cli["strands"] == smooth_hair.strand_count
    assert cli["points"] == smooth_hair.point_count
    assert cli["wisps"] == smooth_hair.summary()  # every count and statistic, exactly
    smooth_hair.write(tmp_path / "py.hair")
    py, cli = (tmp_path / "py.hair").read_bytes(), (tmp_path / "cli.hair").read_bytes()
    # Every byte but the header's 88-byte info field (bytes 40-127): each names its own
    # provenance sidecar (the commands differ: --out, --threads).
    assert py[:40] == cli[:40] and py[128:] == cli[128:]
    assert cli[40:128].startswith(b"Hair Studio; provenance in sidecar .provenance.json, sha256:")
    assert (tmp_path / "cli.hair.provenance.json").exists()
    assert py[40:128].startswith(b"Hair Studio; provenance in sidecar .provenance.json, sha256:")
    assert (tmp_path / "py.hair.provenance.json").exists()


def test_one_and_two_threads_give_bit_identical_strands(smooth, head, smooth_hair):
    one = hs.generate(smooth, head, threads=1)
    two = hs.generate(smooth, head, threads=2)
    assert_same_hair(one, two)
    assert_same_hair(one, smooth_hair)  # threads=0: all hardware threads


def test_arrays_have_the_documented_layout(smooth_hair):
    h = smooth_hair
    s, n = h.strand_count, h.point_count
    assert h.points.shape == (n, 3) and h.points.dtype == np.float32
    assert h.strand_offsets.shape == (s + 1,) and h.strand_offsets.dtype == np.uint32
    assert h.lengths.shape == (s,) and h.lengths.dtype == np.float32
    assert h.wisp_ids.shape == (s,) and h.wisp_ids.dtype == np.uint32
    off = h.strand_offsets.astype(np.int64)
    assert off[0] == 0 and off[-1] == n and np.all(np.diff(off) >= 2)
    expected_ids = np.repeat([r.id for r in h.wisps], [r.strand_count for r in h.wisps])
    np.testing.assert_array_equal(h.wisp_ids, expected_ids)
    firsts = np.cumsum([0] + [r.strand_count for r in h.wisps])[:-1]
    assert [r.first_strand for r in h.wisps] == list(firsts)


def test_lengths_are_the_polylines_arc_lengths_within_the_key_strand_range(smooth_hair):
    h = smooth_hair
    p = h.points.astype(np.float64)
    off = h.strand_offsets.astype(np.int64)
    run = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    arc = run[off[1:] - 1] - run[off[:-1]]
    np.testing.assert_allclose(arc, h.lengths, rtol=1e-6)
    key = np.repeat([r.key_length for r in h.wisps], [r.strand_count for r in h.wisps])
    ratio = h.lengths / key
    assert ratio.min() >= 0.9 - 1e-6 and ratio.max() <= 1.0 + 1e-6


def test_summary_matches_the_arrays(smooth_hair):
    h = smooth_hair
    for row, r in zip(h.summary(), h.wisps):
        assert (row["id"], row["first_strand"], row["strand_count"]) == \
               (r.id, r.first_strand, r.strand_count)
        lengths = h.lengths[r.strands].astype(np.float64)
        # Lengths in cm: the head-unit arrays times the head's cm per unit.
        cm = h.cm_per_unit
        assert row["length_mean_cm"] == pytest.approx(lengths.mean() * cm, rel=1e-12)
        assert row["length_sd_cm"] == pytest.approx(lengths.std() * cm, rel=1e-9, abs=1e-12)
        assert (row["length_min_cm"], row["length_max_cm"]) == (lengths.min() * cm, lengths.max() * cm)
        assert row["area_cm2"] == r.area_cm2 and row["key_length_cm"] == r.key_length * cm
        assert row["achieved_density"] == pytest.approx(r.strand_count / r.area_cm2, rel=1e-15)


# --- views -------------------------------------------------------------------------------------

def test_arrays_are_read_only_views_that_keep_the_hair_alive(smooth, head):
    hair = hs.generate(smooth, head, fraction=0.05)
    for name in ARRAYS:
        a = getattr(hair, name)
        assert a.base is hair, name
        assert not a.flags.owndata and not a.flags.writeable, name
        again = getattr(hair, name)
        assert again.__array_interface__["data"][0] == a.__array_interface__["data"][0], name
        with pytest.raises(ValueError):
            a[0] = 0
    points = hair.points
    kept = points.copy()
    del hair
    gc.collect()
    assert isinstance(points.base, hs.Hair)
    np.testing.assert_array_equal(points, kept)


def test_strand_views(smooth_hair):
    h = smooth_hair
    off = h.strand_offsets
    for i in (0, 1, 5000, h.strand_count - 1):
        s = h.strand(i)
        assert s.shape == (off[i + 1] - off[i], 3) and s.dtype == np.float32
        assert np.shares_memory(s, h.points) and not s.flags.writeable
        np.testing.assert_array_equal(s, h.points[off[i]:off[i + 1]])
    np.testing.assert_array_equal(h.strand(-1), h.strand(h.strand_count - 1))
    with pytest.raises(IndexError):
        h.strand(h.strand_count)
    r = h.wisp(17)
    w = h.wisp_points(17)
    assert np.shares_memory(w, h.points)
    np.testing.assert_array_equal(w, h.points[off[r.first_strand]:off[r.first_strand + r.strand_count]])
    with pytest.raises(KeyError):
        h.wisp(9999)


# --- change parameters and regenerate ----------------------------------------------------------

def test_changing_one_wisps_density_changes_only_that_wisps_strands(smooth, head, smooth_hair):
    before = smooth_hair
    edited = 100
    w = smooth.wisps.by_id(edited)
    w.params.density = 80
    after = hs.generate(smooth, head)

    area = after.wisp(edited).area_cm2
    count = after.wisp(edited).strand_count
    assert count in (int(np.floor(80 * area)), int(np.floor(80 * area)) + 1)
    assert count < before.wisp(edited).strand_count
    assert after.strand_count == before.strand_count - (before.wisp(edited).strand_count - count)
    for r in before.wisps:
        if r.id == edited:
            continue
        a = after.wisp(r.id)
        assert a.strand_count == r.strand_count
        assert np.array_equal(after.wisp_points(r.id), before.wisp_points(r.id)), r.id
        assert np.array_equal(after.lengths[a.strands], before.lengths[r.strands]), r.id

    alone = hs.generate_wisp(smooth, edited, head)
    assert alone.strand_count == count and [x.id for x in alone.wisps] == [edited]
    assert np.array_equal(alone.points, after.wisp_points(edited))


def test_a_wisp_seed_redraws_that_wisp_only(smooth, head):
    before = hs.generate(smooth, head, fraction=0.2)
    smooth.wisps.by_id(3).seed += 1
    after = hs.generate(smooth, head, fraction=0.2)
    assert not np.array_equal(after.wisp_points(3), before.wisp_points(3))
    for wid in (0, 2, 4, 393):
        assert np.array_equal(after.wisp_points(wid), before.wisp_points(wid))


def test_seed_overrides_the_style_seed(smooth, head):
    default = hs.generate(smooth, head, fraction=0.1)
    assert_same_hair(hs.generate(smooth, head, fraction=0.1, seed=smooth.seed), default)
    other = hs.generate(smooth, head, fraction=0.1, seed=7)
    assert not np.array_equal(other.lengths, default.lengths)
    smooth.seed = 7
    assert_same_hair(hs.generate(smooth, head, fraction=0.1), other)


def test_a_fraction_is_exactly_a_prefix_of_every_wisp(smooth, head, smooth_hair):
    part = hs.generate(smooth, head, fraction=0.1)
    for full, r in zip(smooth_hair.wisps, part.wisps):
        assert r.strand_count == int(np.ceil(0.1 * full.strand_count))
        assert np.array_equal(part.lengths[r.strands],
                              smooth_hair.lengths[full.first_strand:full.first_strand + r.strand_count])
    first = part.wisps[0].strand_count
    assert np.array_equal(part.points[:part.strand_offsets[first]],
                          smooth_hair.points[:smooth_hair.strand_offsets[first]])


def test_concurrent_generations_from_python_threads_are_correct(smooth, head):
    expected = hs.generate(smooth, head, fraction=0.2)
    results = [None, None]

    def work(i):
        results[i] = hs.generate(smooth, head, threads=1, fraction=0.2)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert_same_hair(r, expected)


def test_key_strands_one_per_wisp(smooth, head, smooth_hair):
    keys = hs.key_strands(smooth, head)
    assert keys.strand_count == 394
    np.testing.assert_array_equal(keys.wisp_ids, smooth.wisps.ids)
    np.testing.assert_allclose(keys.lengths, [r.key_length for r in smooth_hair.wisps], rtol=1e-7)
    np.testing.assert_array_equal(keys.strand(0)[0], np.float32(smooth.wisps[0].control_points[0]))


# --- errors ------------------------------------------------------------------------------------

@pytest.mark.parametrize("fraction", [0, -0.5, 1.5, float("nan")])
def test_a_fraction_outside_0_1_is_refused(smooth, head, fraction):
    with pytest.raises(hs.InvalidInputError, match=r"fraction: must be a number in \(0, 1\]"):
        hs.generate(smooth, head, fraction=fraction)


def test_bad_generation_arguments_are_refused(smooth, head):
    with pytest.raises(hs.InvalidInputError, match="threads: must be >= 0"):
        hs.generate(smooth, head, threads=-1)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.generate_wisp(smooth, 9999, head)
    assert str(e.value) == "no wisp with id 9999"
    with pytest.raises(hs.DocumentError, match="units"):
        hs.generate(smooth, hs.Head.load(hs.default_head_path(), units="mm"))


def test_a_generation_over_the_memory_budget_is_refused_with_the_estimate(smooth, head):
    with pytest.raises(hs.InvalidInputError,
                       match=r"estimate: .*over the memory budget of 1.00 MiB \(1048576 bytes") as e:
        hs.generate(smooth, head, memory_budget=1 << 20)
    assert "estimate: " in str(e.value)
    hair = hs.generate_wisp(smooth, 0, head, memory_budget=1 << 20)  # one wisp fits
    assert hair.strand_count > 0


def test_a_wisp_with_zero_density_has_no_strands(smooth, head):
    smooth.wisps.by_id(0).params.density = 0
    hair = hs.generate_wisp(smooth, 0, head)
    assert hair.strand_count == 0 and hair.points.shape == (0, 3)
    assert hair.summary()[0]["strand_count"] == 0


# --- writing -----------------------------------------------------------------------------------

def test_write_every_format(smooth, head, tmp_path):
    hair = hs.generate(smooth, head, fraction=0.01)
    hair.write(tmp_path / "a.hair")
    data = (tmp_path / "a.hair").read_bytes()
    assert data[:4] == b"HAIR"
    assert int.from_bytes(data[4:8], "little") == hair.strand_count
    assert int.from_bytes(data[8:12], "little") == hair.point_count
    hair.write(tmp_path / "a.obj")
    obj = (tmp_path / "a.obj").read_text()
    # One two-vertex 'l' per segment (what Blender reads whole) unless asked for polylines.
    assert obj.count("\nl ") == hair.point_count - hair.strand_count
    assert "o wisp_393" in obj
    hair.write(tmp_path / "p.obj", obj_lines="polylines")
    assert (tmp_path / "p.obj").read_text().count("\nl ") == hair.strand_count
    hair.write(tmp_path / "g.usda", usd_wisp_groups="primvar")
    usda = (tmp_path / "g.usda").read_text()
    assert usda.count("def BasisCurves") == 1 and "int[] primvars:groom_group_id = [" in usda
    hair.write(tmp_path / "a.usda", units="mm")
    assert "metersPerUnit = 0.001" in (tmp_path / "a.usda").read_text()
    hair.write_summary(tmp_path / "a.csv")
    assert (tmp_path / "a.csv").read_text().splitlines()[0].startswith("id,first_strand,strand_count")


def test_write_errors(smooth, head, tmp_path):
    hair = hs.generate(smooth, head, fraction=0.01)
    with pytest.raises(hs.InvalidInputError, match=r"\.txt"):
        hair.write(tmp_path / "a.txt")
    with pytest.raises(hs.InvalidInputError, match=r"obj_lines: 'lines' is not an OBJ line layout"):
        hair.write(tmp_path / "a.obj", obj_lines="lines")
    with pytest.raises(hs.InvalidInputError, match=r"usd_wisp_groups: 'groups' .*prims or primvar"):
        hair.write(tmp_path / "a.usda", usd_wisp_groups="groups")
    assert not (tmp_path / "a.obj").exists() and not (tmp_path / "a.usda").exists()
    with pytest.raises(hs.IOError) as e:
        hair.write(tmp_path / "no" / "such" / "dir" / "a.hair")
    assert "a.hair" in str(e.value)


def test_generation_releases_the_gil(smooth, head):
    # While a worker thread is inside generate, this thread must keep running. Holding the GIL
    # would allow it a couple of ticks at most (before the call takes it, after it returns).
    state = {"inside": False, "ticks": 0}

    def work():
        state["inside"] = True
        hs.generate(smooth, head, threads=1)
        state["inside"] = False

    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        if state["inside"]:
            state["ticks"] += 1
        time.sleep(0.001)
    t.join()
    assert state["ticks"] >= 10


# --- fitting wisps to hair -----------------------------------------------------------------------

def test_fit_style_recovers_the_wisps_of_generated_hair(small_style, small_head):
    reference = hs.generate(small_style, small_head)
    style, report = hs.fit_style(reference, small_head, wisps=3, seed=5)
    assert len(style.wisps) == 3
    assert report["reference_strands"] == reference.strand_count
    assert report["fitted_strands"] == reference.strand_count
    assert report["roots"]["off_scalp"] == [] and report["unreached"] == []
    assert [w["wisp_id"] for w in report["wisps"]] == [w.id for w in style.wisps]
    assert sum(w["members"] for w in report["wisps"]) == reference.strand_count
    # Each fitted wisp's density is its members over its area, as the document has it.
    for w, fitted in zip(style.wisps, report["wisps"]):
        assert w.params.density == pytest.approx(fitted["members"] / fitted["area_cm2"], rel=1e-12)
        assert fitted["key_rms_cm"] <= 0.02 + 1e-12
    # The fitted style generates, and the same inputs give the same document.
    again, _ = hs.fit_style(reference, small_head, wisps=3, seed=5, threads=1)
    assert again.to_json() == style.to_json()
    regenerated = hs.generate(style, small_head)
    assert abs(regenerated.strand_count - reference.strand_count) < 0.1 * reference.strand_count


def test_fit_style_refuses_more_wisps_than_strands(small_style, small_head):
    reference = hs.generate(small_style, small_head)
    with pytest.raises(hs.InvalidInputError):
        hs.fit_style(reference, small_head, wisps=reference.strand_count + 1)
    with pytest.raises(hs.InvalidInputError):
        hs.fit_style(reference, small_head, wisps=0)
    with pytest.raises(hs.InvalidInputError, match="mean"):
        hs.fit_style(reference, small_head, wisps=2, key="median")
