"""hairstudio's statistics: the figures of libhair/include/hair/analysis/hair_statistics.h, the same values and the same
file bytes as `hairgen stats`, handed out as read-only numpy views."""

import gc
import json
import math
import os

import numpy as np
import pytest

import hairstudio as hs

from conftest import run_hairgen


def column(values):
    """A JSON list of figures as floats, null (a figure that does not exist) as NaN."""
    return np.array([math.nan if v is None else v for v in values], dtype=np.float64)


@pytest.fixture(scope="module")
def seeded(small_style_pristine, small_head):
    """The small style generated with seed 7 (not the style's own, 1) and its statistics, 12 bins."""
    hair = hs.generate(small_style_pristine, small_head, seed=7)
    return hair, hs.style_statistics(small_style_pristine, small_head, hair, bins=12)


@pytest.fixture(scope="module")
def cli_stats(hairgen, small_style_path, tmp_path_factory):
    """`hairgen stats` of the small style, seed 7, 12 bins, as JSON and CSV (with its sidecar)."""
    work = tmp_path_factory.mktemp("cli_stats")
    for out in ("stats.json", "stats.csv"):
        run_hairgen(hairgen, "stats", "--style", small_style_path, "--out", out, "--seed", 7,
                    "--bins", 12, "--threads", 1, cwd=work)
    return work


# --- the same as hairgen stats -----------------------------------------------------------------

def test_json_has_every_value_of_hairgen_stats(seeded, cli_stats):
    _, stats = seeded
    cli = json.loads((cli_stats / "stats.json").read_text())
    assert "provenance" in cli
    del cli["provenance"]
    assert json.loads(stats.to_json()) == cli  # every figure of every wisp, exactly


def test_json_and_csv_bytes_equal_hairgen_stats_with_its_record(
        seeded, cli_stats, small_style_pristine, small_head, tmp_path):
    _, stats = seeded
    for name in ("stats.json", "stats.csv"):
        record = hs.hairgen_stats_record(small_style_pristine, small_head, name, bins=12, seed=7,
                                         threads=1)
        cli_program = json.loads((cli_stats / "stats.json").read_text())["provenance"]["program"]
        assert json.loads(record)["program"] == cli_program, \
            "the module and hairgen are of different builds (git_commit): build both"
        stats.write(tmp_path / name, record=record)
        assert (tmp_path / name).read_bytes() == (cli_stats / name).read_bytes(), name
    # The CSV's record is in its sidecar, as hairgen's.
    sidecar = "stats.csv.provenance.json"
    assert (tmp_path / sidecar).read_bytes() == (cli_stats / sidecar).read_bytes()
    assert stats.to_csv() == (cli_stats / "stats.csv").read_text()
    assert stats.to_json(record=record.replace('"csv"', '"json"')) != stats.to_json()


def test_a_wisps_csv_is_its_slice_of_the_style_table(seeded, small_style_pristine, small_head, tmp_path):
    hair, stats = seeded
    header, *rows = stats.to_csv().splitlines(keepends=True)
    for w in stats.wisps:
        mine = [r for r in rows if r.startswith(f"wisp,{w.wisp_id},")]
        assert w.to_csv() == header + "".join(mine)
    # Alone, as generate_wisp makes it (first_strand is then 0), it is written the same way.
    alone = hs.wisp_statistics(small_style_pristine, small_head,
                               hs.generate_wisp(small_style_pristine, 101, small_head, seed=7),
                               101, bins=12)
    alone.write(tmp_path / "w.csv")
    assert (tmp_path / "w.csv").read_text() == alone.to_csv()
    assert alone.to_csv().replace(",first_strand,,0\n", "") == \
        stats.wisp(101).to_csv().replace(f",first_strand,,{stats.wisp(101).first_strand}\n", "")
    with pytest.raises(hs.InvalidInputError):
        alone.write(tmp_path / "w.json")


def test_without_a_record_the_json_differs_only_by_the_provenance_object(seeded, cli_stats, tmp_path):
    _, stats = seeded
    stats.write(tmp_path / "plain.json", provenance=False)
    stats.write(tmp_path / "plain.csv", provenance=False)
    assert not (tmp_path / "plain.csv.provenance.json").exists()
    assert (tmp_path / "plain.csv").read_bytes() == (cli_stats / "stats.csv").read_bytes()
    # hairgen's text with its "provenance" object (2-space indented, after "version") cut out.
    cli = (cli_stats / "stats.json").read_text()
    start = cli.index('  "provenance": {\n')
    end = cli.index("\n  },\n", start) + len("\n  },\n")
    assert (tmp_path / "plain.json").read_text() == cli[:start] + cli[end:]


def test_hairgen_reproduces_the_modules_file(seeded, small_style_pristine, small_head, hairgen, tmp_path):
    _, stats = seeded
    record = hs.hairgen_stats_record(small_style_pristine, small_head, "s.json", bins=12, seed=7,
                                     threads=1)
    stats.write(tmp_path / "s.json", record=record)
    assert json.loads(hs.read_provenance(tmp_path / "s.json")) == json.loads(record)
    run_hairgen(hairgen, "reproduce", "s.json", "--out", "again.json", cwd=tmp_path)
    assert (tmp_path / "again.json").read_bytes() == (tmp_path / "s.json").read_bytes()


def test_figures_are_the_cli_values(seeded, cli_stats):
    hair, stats = seeded
    cli = json.loads((cli_stats / "stats.json").read_text())
    assert stats.seed == cli["seed"] == 7 and hair.seed == 7
    assert stats.options == cli["options"]
    assert stats.density.strand_count == cli["style"]["density"]["strand_count"] == hair.strand_count
    for w, c in zip(stats.wisps, cli["wisps"], strict=True):
        assert w.wisp_id == c["id"] and w.name == c["name"]
        # The file names the parameter lengths' unit (cm, as the style sets them).
        requested = {k.removesuffix("_cm"): v for k, v in c["requested"].items()}
        assert w.params == requested
        h = w.length_histogram
        assert h.bins == 12
        np.testing.assert_array_equal(h.counts, [b["count"] for b in c["length_histogram"]["bins"]])
        np.testing.assert_array_equal(h.expected, [b["expected"] for b in c["length_histogram"]["bins"]])
        np.testing.assert_array_equal(h.edges[:-1], [b["lower_cm"] for b in c["length_histogram"]["bins"]])
        assert h.edges[-1] == c["length_histogram"]["upper_cm"]
        assert w.key_length == c["key_length_cm"] and w.length.mean == c["length"]["mean_cm"]
        fit = c["length_histogram"]["fit"]
        assert w.length_fit.chi_square == fit["chi_square"]
        assert w.length_fit.degrees_of_freedom == fit["degrees_of_freedom"]
        points = c["offsets"]["control_points"]
        np.testing.assert_array_equal(w.offsets.offset.mean, column(p["offset"]["mean_cm"] for p in points))
        np.testing.assert_array_equal(w.offsets.offset.sd, column(p["offset"]["sd_cm"] for p in points))
        np.testing.assert_array_equal(w.offsets.offset.count, [p["offset"]["count"] for p in points])
        np.testing.assert_array_equal(w.offsets.key_distance.max,
                                      column(p["key_distance"]["max_cm"] for p in points))
        assert w.offset_growth_fit.slope == c["offsets"]["growth_fit"]["slope_cm_per_control_point"]
        tris = c["root_density"]["triangles"]
        np.testing.assert_array_equal(w.root_density.triangles, [t["triangle"] for t in tris])
        np.testing.assert_array_equal(w.root_density.triangle_roots, [t["roots"] for t in tris])
        np.testing.assert_array_equal(w.root_density.triangle_density, [t["density"] for t in tris])
        assert w.root_density.roots == c["root_density"]["roots"] == w.density.strand_count


def test_single_figure_functions_equal_the_bundle(seeded, small_style_pristine, small_head):
    hair, stats = seeded
    args = (small_style_pristine, small_head, hair)
    assert hs.style_density(*args).achieved_density == stats.density.achieved_density
    rel = hs.style_length_histogram(*args, bins=12)
    np.testing.assert_array_equal(rel.counts, stats.relative_length_histogram.counts)
    np.testing.assert_array_equal(rel.expected, stats.relative_length_histogram.expected)
    np.testing.assert_array_equal(hs.style_offset_profile(*args).offset.mean,
                                  stats.offsets.offset.mean)
    root = hs.style_root_density_map(*args)
    np.testing.assert_array_equal(root.triangle_roots, stats.root_density.triangle_roots)
    assert hs.key_length_statistics(small_style_pristine, small_head).mean == stats.key_length.mean
    assert hs.relative_length_statistics(hair).mean == stats.relative_length.mean
    assert hs.length_statistics(hair).sd == stats.length.sd
    for w in stats.wisps:
        one = hs.wisp_statistics(*args, w.wisp_id, bins=12)
        np.testing.assert_array_equal(one.length_histogram.counts, w.length_histogram.counts)
        assert hs.wisp_density(*args, w.wisp_id).expected_strand_count == w.density.expected_strand_count
        np.testing.assert_array_equal(hs.wisp_length_histogram(*args, w.wisp_id, bins=12).expected,
                                      w.length_histogram.expected)
        np.testing.assert_array_equal(hs.wisp_offset_profile(*args, w.wisp_id).key_distance.sd,
                                      w.offsets.key_distance.sd)
        np.testing.assert_array_equal(hs.wisp_root_density_map(*args, w.wisp_id).root_distance,
                                      w.root_density.root_distance)
        r = hair.wisp(w.wisp_id)
        assert hs.length_statistics(hair, r).mean == w.length.mean
        assert hs.length_statistics(hair, r.strands).max == w.length.max
        assert hs.fit_offset_growth(w.offsets).slope == w.offset_growth_fit.slope
        assert hs.chi_square_fit(w.length_histogram).p_value == w.length_fit.p_value
    assert stats.wisp(101).wisp_id == 101
    assert hair.statistics(small_style_pristine, small_head, bins=12).to_json() == stats.to_json()


def test_figures_agree_with_numpy_on_the_strands(seeded):
    hair, stats = seeded
    lengths = hair.lengths.astype(np.float64)
    assert stats.length.count == len(lengths)
    assert stats.length.mean == pytest.approx(lengths.mean(), rel=1e-12)
    assert stats.length.sd == pytest.approx(lengths.std(), rel=1e-10)  # population sd
    for w in stats.wisps:
        wl = lengths[hair.wisp(w.wisp_id).strands]
        h = w.length_histogram
        counts, _ = np.histogram(wl, bins=h.edges)
        # numpy's bins are the same up to values within float rounding of an edge.
        assert np.abs(counts - h.counts).sum() <= 2
        assert h.counts.sum() + h.below + h.above == len(wl)
        assert h.expected.sum() == pytest.approx(len(wl), rel=1e-9)  # all mass in range
        rd = w.root_density
        assert rd.triangle_roots.sum() == len(wl)
        np.testing.assert_allclose(rd.triangle_density * rd.triangle_area_cm2, rd.triangle_roots,
                                   rtol=1e-12)


def test_offsets_grow_by_the_requested_growth_per_control_point(seeded):
    # No shape variation: each member's offset grows by exactly offset_growth per control point
    # (to float32 rounding of the points), wherever every member still counts; near the tip only
    # the members that reach on count, so the fitted slope is close to it but not exact.
    _, stats = seeded
    for w in stats.wisps:
        n = w.density.strand_count
        mean, count = w.offsets.offset.mean, w.offsets.offset.count
        full = int(np.argmax(count < n)) if (count < n).any() else len(count)
        assert full >= 5
        np.testing.assert_allclose(np.diff(mean[1:full]), w.params["offset_growth"], atol=1e-6)
        assert w.offset_growth_fit.slope == pytest.approx(w.params["offset_growth"], rel=0.01)
        # E|o0| = 3/4 max_offset for a uniform ball; sd of |o0| is sqrt(3/80) max_offset, so the
        # mean over n members is within 5 standard errors of it.
        se = math.sqrt(3 / 80) * w.params["max_offset"] / math.sqrt(n)
        assert mean[1] == pytest.approx(0.75 * w.params["max_offset"], abs=5 * se)


def test_statistics_use_the_seed_the_hair_was_generated_with(small_style, small_head, seeded):
    hair, stats = seeded
    assert hs.style_statistics(small_style, small_head, hair, bins=12, seed=7).to_json() == stats.to_json()
    with pytest.raises(hs.InvalidInputError) as e:
        hs.style_statistics(small_style, small_head, hair, seed=1)
    assert "wisp" in str(e.value) and "seed 1" in str(e.value)


# --- arrays ------------------------------------------------------------------------------------

def test_arrays_are_read_only_views_that_keep_their_statistics_alive(small_style, small_head, small_hair):
    stats = hs.style_statistics(small_style, small_head, small_hair)
    w = stats.wisps[0]
    views = {
        "counts": w.length_histogram.counts,
        "expected": w.length_histogram.expected,
        "offset mean": w.offsets.offset.mean,
        "key sd": w.offsets.key_distance.sd,
        "triangles": stats.root_density.triangles,
        "density": stats.root_density.triangle_density,
        "root distance": stats.root_density.root_distance,
    }
    copies = {k: v.copy() for k, v in views.items()}
    for name, v in views.items():
        assert not v.flags.writeable, name
        assert not v.flags.owndata and v.base is not None, name  # a view, not a copy
        with pytest.raises(ValueError):
            v[0] = 0
    assert views["counts"].dtype == np.uint64 and views["offset mean"].dtype == np.float64
    assert views["triangles"].dtype == np.uint32
    # A strided view into the per-control-point structs: the means sit 40 bytes apart.
    assert views["offset mean"].strides == (40,)
    del stats, w
    gc.collect()
    for name, v in views.items():
        np.testing.assert_array_equal(v, copies[name], err_msg=name)


def test_histogram_from_values_and_expected_counts():
    h = hs.make_histogram(0.0, 1.0, 4, values=[0.1, 0.3, 0.3, 0.99, 1.0, -0.5, 2.0])
    np.testing.assert_array_equal(h.counts, [1, 2, 0, 2])
    assert (h.below, h.above, h.bins) == (1, 1, 4)
    assert h.bin_of(0.6) == 2 and h.bin_of(-1) == -1 and h.bin_of(5) == 4
    np.testing.assert_array_equal(h.edges, [0, 0.25, 0.5, 0.75, 1.0])
    assert len(h.expected) == 0
    model = hs.TruncatedNormal(0.5, 0.0, 0.0, 1.0)  # a point mass at 0.5
    with_model = hs.add_expected_counts(h, model, 6.0)
    np.testing.assert_array_equal(with_model.expected, [0, 0, 6, 0])
    assert len(h.expected) == 0  # the argument is unchanged
    d = hs.requested_length_distribution(0.02, 10.0)
    assert (d.mean, d.sd, d.lower, d.upper) == pytest.approx((9.5, 0.2, 9.0, 10.0))
    assert d.probability(9.0, 10.0) == pytest.approx(1.0)


# --- errors ------------------------------------------------------------------------------------

@pytest.mark.parametrize("bins", [0, -3, hs.max_histogram_bins + 1])
def test_bad_bins_raise_libhairs_message(small_style, small_head, small_hair, bins):
    with pytest.raises(hs.InvalidInputError) as e:
        hs.style_statistics(small_style, small_head, small_hair, bins=bins)
    assert "bins" in str(e.value) and str(bins) in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.make_histogram(0.0, 1.0, bins)
    assert "bins" in str(e.value)


def test_bad_ranges_and_options_are_refused(small_style, small_head, small_hair):
    with pytest.raises(hs.InvalidInputError):
        hs.make_histogram(1.0, 1.0, 10)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.style_statistics(small_style, small_head, small_hair, min_expected=0)
    assert "min_expected" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.chi_square_fit(hs.make_histogram(0.0, 1.0, 3))  # no expected counts
    assert "expected" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.length_histogram(small_hair, 0.0, 10.0, strands=slice(0, 10, 2))
    assert "step 1" in str(e.value)


def test_hair_of_another_document_is_refused_naming_the_wisp(small_style, small_head, small_hair):
    small_style.wisps.by_id(101).params.density = 80
    with pytest.raises(hs.InvalidInputError) as e:
        hs.style_statistics(small_style, small_head, small_hair)
    assert "101" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.wisp_statistics(small_style, small_head, small_hair, 999)
    assert "999" in str(e.value)


def test_a_record_needs_the_files_the_style_and_head_came_from(small_style, small_head):
    small_style.seed = 99
    with pytest.raises(hs.InvalidInputError) as e:
        hs.hairgen_stats_record(small_style, small_head, "x.json")
    assert "edited since it was loaded" in str(e.value) and "sweep_style.json" in str(e.value)
    parsed = hs.Style.parse(small_style.to_json())
    with pytest.raises(hs.InvalidInputError) as e:
        hs.hairgen_stats_record(parsed, small_head, "x.json")
    assert "not loaded from one" in str(e.value)
    # A scalp file is hairgen's --scalp, which these records do not describe.
    sidecar = hs.data_dir() / "mannequin_head.scalp.txt"
    given = hs.Head.load(small_head.source_path, scalp=sidecar)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.hairgen_stats_record(hs.Style.load(small_style.source_path), given, "x.json")
    assert "--scalp" in str(e.value)


def test_a_malformed_record_is_a_document_error(seeded, tmp_path):
    _, stats = seeded
    with pytest.raises(hs.DocumentError) as e:
        stats.write(tmp_path / "x.json", record='{"format": "hair-studio-provenance"}')
    assert str(e.value).startswith("record: ")
    assert not (tmp_path / "x.json").exists()
    with pytest.raises(hs.InvalidInputError) as e:
        stats.write(tmp_path / "x.txt")
    assert "x.txt" in str(e.value)


def test_shape_figures_read_back_a_curl_written_into_the_style_file(small_style_path, tmp_path):
    """A curl (issue 13's shape operators) added to the small style's defaults in its file: the
    statistics' ShapeFigures measure it back (docs/statistics.md: within a few %), and a style
    without one has no turning residual."""
    with open(small_style_path, encoding="utf-8") as f:
        doc = json.load(f)
    doc["head"]["path"] = os.path.normpath(
        os.path.join(os.path.dirname(small_style_path), doc["head"]["path"]))
    doc["defaults"]["params"]["shape"] = {"curl": {"radius": 0.3, "pitch": 0.6}}
    for w in doc["wisps"]:
        w.get("params", {}).pop("shape", None)
    path = tmp_path / "curled.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    style = hs.Style.load(str(path))
    head = style.load_head()
    stats = hs.style_statistics(style, head, hs.generate(style, head))
    assert stats.shape.members > 100
    assert abs(stats.shape.curl_radius - 0.3) < 0.03 * 0.3, stats.shape
    assert abs(stats.shape.curl_pitch - 0.6) < 0.05 * 0.6, stats.shape
    assert abs(stats.wisps[0].shape.curl_radius - 0.3) < 0.05 * 0.3, stats.wisps[0].shape

    plain = hs.Style.load(small_style_path)
    plain_stats = hs.style_statistics(plain, head, hs.generate(plain, head))
    assert plain_stats.shape.residual_rms < 0.05, plain_stats.shape
