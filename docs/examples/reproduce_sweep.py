#!/usr/bin/env python3
"""Reproduce a hairgen sweep in Python: the same runs through the hairstudio module, the same rows.

Runs a small `hairgen sweep` (a grid of wisp parameters and seeds), reads its sweep.csv, then makes
every run again with the module, one step at a time as hairgen does (the run's settings applied
to the style, the style generated with the run's seed, its statistics, the row of figures), and
checks that every value of every row equals the CSV's. Prints a table of the runs; with
matplotlib installed it also plots one figure against the first varied parameter, per seed
(reproduce_sweep.png). Exits 1 when a value differs. Run from the repository root:

    PYTHONPATH=build/dev/python /usr/bin/python3 docs/examples/reproduce_sweep.py

(see docs/python.md; `--help` lists the options).
"""

import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import hairstudio as hs
except ImportError as e:
    sys.exit(f"reproduce_sweep: {e}; build the module (HAIR_BUILD_PYTHON) and put its folder on "
             "PYTHONPATH, e.g. PYTHONPATH=build/dev/python /usr/bin/python3 "
             "docs/examples/reproduce_sweep.py")

REPOSITORY = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DEFAULT_VARY = ["100.density=80:160:40", "100.max_offset=0.1:0.3:0.1"]


def find_hairgen(given):
    if given:
        return given
    for preset in ("release", "dev"):
        path = os.path.join(REPOSITORY, "build", preset, "hairgen", "hairgen")
        if os.access(path, os.X_OK):
            return path
    sys.exit("reproduce_sweep: no hairgen in build/release or build/dev; build it or give --hairgen")


def cell_value(text, like):
    """A CSV cell as the module's value type: int, float, or NaN for an empty cell."""
    if text == "":
        return math.nan
    return int(text) if isinstance(like, int) else float(text)


def same(a, b):
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--hairgen", help="hairgen binary (default: build/release or build/dev)")
    parser.add_argument("--style", default=None, help="style file (default: the smooth demo style)")
    parser.add_argument("--vary", action="append",
                        help="WISP.PARAM=START:STOP:STEP, repeatable (default: "
                             + " ".join(DEFAULT_VARY) + ")")
    parser.add_argument("--seeds", default="1:2", help="seed range A:B (default 1:2)")
    parser.add_argument("--bins", type=int, default=20, help="length histogram bins (default 20)")
    parser.add_argument("--jobs", type=int, default=0, help="hairgen sweep --jobs (0: its default)")
    parser.add_argument("--out", help="sweep folder (default: a temporary folder, removed after)")
    parser.add_argument("--figure", help="column to plot against the first varied parameter "
                                         "(default: the first varied wisp's achieved density)")
    parser.add_argument("--plot", default="reproduce_sweep.png",
                        help="where to save the plot when matplotlib is available")
    parser.add_argument("--no-plot", action="store_true", help="do not plot")
    args = parser.parse_args()
    vary = args.vary or DEFAULT_VARY
    style_path = args.style or str(hs.demo_style_path("smooth_medium"))
    hairgen = find_hairgen(args.hairgen)

    out = args.out or tempfile.mkdtemp(prefix="reproduce_sweep_")
    try:
        # 1. The sweep, by hairgen.
        command = [hairgen, "sweep", "--style", style_path, "--seeds", args.seeds,
                   "--bins", str(args.bins), "--out", out]
        for v in vary:
            command += ["--vary", v]
        if args.jobs:
            command += ["--jobs", str(args.jobs)]
        shown = ["hairgen"] + command[1:]
        shown[shown.index("--style") + 1] = os.path.relpath(style_path)
        print("$ " + " ".join(shown).replace(out, "OUT"))
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"reproduce_sweep: hairgen sweep failed ({done.returncode}):\n{done.stderr}")
        print(done.stdout.strip().splitlines()[-1].replace(out, "OUT"))
        with open(os.path.join(out, "sweep.csv"), newline="") as f:
            table = list(csv.DictReader(f))

        # 2. The same runs, by the module: the grid numbers them as hairgen does.
        style = hs.Style.load(style_path)
        head = style.load_head()
        grid = hs.ParameterGrid(vary, args.seeds)
        grid.validate(style)
        print(f"style: {style.name}, {len(style.wisps)} wisps; {grid.run_count} runs "
              f"({' x '.join(str(len(v)) for v in grid.values)} values x {grid.seeds.count} seeds)")
        if len(table) != grid.run_count or list(table[0]) != grid.columns:
            sys.exit("reproduce_sweep: sweep.csv does not have the grid's runs and columns")

        rows = []
        differences = 0
        for run in grid:
            varied = hs.apply_settings(style, run.settings)
            hair = hs.generate(varied, head, seed=run.seed)
            stats = hs.style_statistics(varied, head, hair, bins=args.bins)
            values = hs.sweep_row(run, stats).to_dict()
            cells = table[run.index]
            wrong = [c for c, v in values.items() if not same(v, cell_value(cells[c], v))]
            differences += len(wrong)
            rows.append((values, wrong))
    finally:
        if not args.out:
            shutil.rmtree(out, ignore_errors=True)

    # 3. The table.
    targets = [str(t) for t in grid.targets]
    wisps = hs.varied_wisps(grid.targets)
    prefix = f"wisp{wisps[0]}_" if wisps else ""
    shown_columns = ["run", "seed"] + targets + [
        "strand_count", prefix + "strand_count", prefix + "achieved_density",
        prefix + "length_mean_cm", "relative_length_p"]
    shown_columns = list(dict.fromkeys(shown_columns))
    widths = [max(len(c), 8) for c in shown_columns]
    print()
    print(" ".join(c.rjust(w) for c, w in zip(shown_columns, widths)) + "  equal")
    print("-" * (sum(widths) + len(widths) + 6))
    for values, wrong in rows:
        cells = []
        for c, w in zip(shown_columns, widths):
            v = values[c]
            cells.append((str(v) if isinstance(v, int) else f"{v:.6g}").rjust(w))
        n = len(values)
        print(" ".join(cells) + f"  {n - len(wrong)}/{n}" + (f" (differ: {', '.join(wrong)})" if wrong else ""))
    print()
    if differences:
        print(f"{differences} values differ from hairgen's sweep.csv")
    else:
        print(f"every value of all {len(rows)} rows ({len(rows) * len(grid.columns)} values) "
              "equals hairgen's sweep.csv")

    if not args.no_plot:
        plot(args, grid, rows, prefix)
    return 1 if differences else 0


def plot(args, grid, rows, prefix):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no plot)")
        return
    x_column = str(grid.targets[0])
    figure = args.figure or (prefix + "achieved_density" if prefix else "achieved_density")
    if figure not in grid.columns:
        print(f"(no column {figure}: no plot)")
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for seed in range(grid.seeds.first, grid.seeds.last + 1):
        these = [v for v, _ in rows if v["seed"] == seed]
        ax.plot([v[x_column] for v in these], [v[figure] for v in these], "o", alpha=0.7,
                label=f"seed {seed}")
    if figure.endswith("achieved_density"):
        xs = sorted({v[x_column] for v, _ in rows})
        ax.plot(xs, xs if x_column.endswith(".density") else [math.nan] * len(xs), "k--",
                linewidth=0.8, label="requested")
    ax.set_xlabel(x_column)
    ax.set_ylabel(figure)
    ax.set_title(f"{figure} against {x_column} (hairgen sweep, reproduced in Python)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    print(f"plot: {args.plot}")


if __name__ == "__main__":
    sys.exit(main())
