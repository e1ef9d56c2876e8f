"""hairstudio's parameter sweeps: the grammar, values and numbering of libhair/include/hair/experiments/parameter_sweep.h,
and runs whose rows are `hairgen sweep`'s, value for value and byte for byte."""

import csv
import math

import pytest

import hairstudio as hs

from conftest import run_hairgen

VARY = ["100.density=80:160:40", "all.length_sd=0.01:0.03:0.02"]
SEEDS = "1:2"


@pytest.fixture(scope="module")
def cli_sweep(hairgen, small_style_path, tmp_path_factory):
    """`hairgen sweep` of the small style over VARY and SEEDS (3 x 2 values x 2 seeds = 12 runs)."""
    work = tmp_path_factory.mktemp("sweep")
    args = ["sweep", "--style", small_style_path]
    for v in VARY:
        args += ["--vary", v]
    run_hairgen(hairgen, *args, "--seeds", SEEDS, "--bins", 10, "--out", "sw", "--jobs", 2, cwd=work)
    return work / "sw"


def test_values_and_numbering_are_hairgens():
    r = hs.ParameterRange("100.max_offset=0.1:0.3:0.05")
    assert r.values() == [0.1, 0.15, 0.2, 0.25, 0.3]  # as typed, not 0.15000000000000002
    assert str(r) == "100.max_offset=0.1:0.3:0.05"
    assert (r.target.wisp, r.target.parameter) == (100, "max_offset")
    assert hs.parse_parameter_range("all.density=120").values() == [120.0]
    assert hs.parse_parameter_range("all.density=120").target.wisp is None
    # docs/experiments.md: the acceptance sweep's run 48 is (80, 0.25, 0.02, seed 1).
    grid = hs.ParameterGrid(["100.density=80:160:20", "100.max_offset=0.1:0.3:0.05",
                             "all.length_sd=0.01:0.05:0.01"], "1:3")
    assert grid.run_count == len(grid) == 375
    run = grid.run(48)
    assert (run.index, run.seed) == (48, 1)
    assert [(str(s.target), s.value) for s in run.settings] == \
           [("100.density", 80.0), ("100.max_offset", 0.25), ("all.length_sd", 0.02)]
    assert grid[-1].index == 374 and grid[-1].seed == 3
    assert [r.index for r in grid][:4] == [0, 1, 2, 3]
    assert grid.columns[:5] == ["run", "seed", "100.density", "100.max_offset", "all.length_sd"]
    assert hs.varied_wisps(grid.targets) == [100]
    assert str(hs.SeedRange("4")) == "4" and hs.SeedRange("2:5").count == 4
    assert hs.ParameterGrid(VARY, 7).seeds.first == 7


def test_rows_equal_hairgen_sweeps_csv(cli_sweep, small_style_pristine, small_head):
    grid = hs.ParameterGrid(VARY, SEEDS)
    text = (cli_sweep / "sweep.csv").read_text()
    lines = text.splitlines(keepends=True)
    assert lines[0] == hs.sweep_csv_header(grid.targets)
    with open(cli_sweep / "sweep.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert len(table) == grid.run_count == 12
    for run in grid:
        row = hs.measure_sweep_run(small_style_pristine, small_head, run, bins=10, threads=1)
        assert row.csv_line() == lines[1 + run.index]  # byte for byte
        cells = table[run.index]
        values = row.to_dict()
        assert list(values) == list(cells) == grid.columns
        for column, value in values.items():
            if cells[column] == "":
                assert math.isnan(value), column
            else:
                assert value == (int(cells[column]) if isinstance(value, int) else float(cells[column])), column


def test_a_run_is_its_settings_generated_with_its_seed_and_measured(small_style_pristine, small_head):
    grid = hs.ParameterGrid(VARY, SEEDS)
    run = grid.run(7)
    varied = hs.apply_settings(small_style_pristine, run.settings)
    assert varied.wisps.by_id(100).params.density == run.settings[0].value == 120
    assert all(w.params.length_sd == run.settings[1].value for w in varied.wisps)
    assert small_style_pristine.wisps.by_id(100).params.density == 160  # a copy was changed
    hair = hs.generate(varied, small_head, seed=run.seed)
    stats = hs.style_statistics(varied, small_head, hair, bins=10)
    row = hs.sweep_row(run, stats)
    assert row.csv_line() == hs.measure_sweep_run(small_style_pristine, small_head, run, bins=10).csv_line()
    assert row.strand_count == hair.strand_count and row.seed == run.seed == 2
    assert row.wisps[0].wisp_id == 100
    assert row.wisps[0].strand_count == hair.wisp(100).strand_count
    assert row.relative_length_fit.p_value == stats.relative_length_fit.p_value


def test_apply_parameter_sets_by_name_with_libhairs_checks(small_style):
    hs.apply_parameter(small_style, "101.max_offset", 0.25)
    assert small_style.wisps.by_id(101).params.max_offset == 0.25
    hs.apply_parameter(small_style, hs.ParameterTarget("all.samples_per_segment"), 6)
    assert {w.params.samples_per_segment for w in small_style.wisps} == {6}
    with pytest.raises(hs.InvalidInputError) as e:
        hs.apply_parameter(small_style, "100.density", 2500)
    assert str(e.value).startswith("100.density: ") and "[0, 2000]" in str(e.value)
    assert small_style.wisps.by_id(100).params.density == 160  # unchanged
    with pytest.raises(hs.InvalidInputError) as e:
        hs.apply_parameter(small_style, "all.samples_per_segment", 2.5, where="my sweep")
    assert str(e.value).startswith("my sweep")
    with pytest.raises(hs.InvalidInputError) as e:
        hs.apply_parameter(small_style, "999.density", 80)
    assert "999" in str(e.value)


def test_bad_ranges_and_grids_are_refused_with_libhairs_messages(small_style):
    with pytest.raises(hs.InvalidInputError) as e:
        hs.parse_parameter_range("100.density=80:160:0")
    assert str(e.value).startswith("--vary 100.density=80:160:0: ") and "STEP must be a number > 0" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.ParameterTarget("100.colour")
    assert "unknown parameter \"colour\"" in str(e.value) and "density" in str(e.value)
    with pytest.raises(hs.InvalidInputError):
        hs.ParameterTarget("x.density")
    with pytest.raises(hs.InvalidInputError) as e:
        hs.ParameterGrid(["100.density=80:160:20", "100.density=1:2:1"])
    assert "100.density" in str(e.value)
    with pytest.raises(hs.InvalidInputError) as e:
        hs.parse_seed_range("5:2")
    assert "5:2" in str(e.value)
    grid = hs.ParameterGrid(["100.density=80:2500:20"])
    with pytest.raises(hs.InvalidInputError) as e:
        grid.validate(small_style)
    assert "--vary 100.density=80:2500:20" in str(e.value) and "2020" in str(e.value)
    with pytest.raises(hs.InvalidInputError):
        grid.run(grid.run_count)
    with pytest.raises(IndexError):
        grid[grid.run_count]
