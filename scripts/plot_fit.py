#!/usr/bin/env python3
"""Plots the figures of fits against K: the table `hairgen fit --wisps K1,K2,... --table T.csv`
writes (docs/fit.md), as one PNG of three panels sharing the K axis:

  1. how near the regenerated hair is to the reference: the mean, median and 95th percentile of
     the symmetric nearest-strand distance and the Hausdorff distance (cm);
  2. the point F1 at each threshold of the table (2 mm and 20 deg, 3 mm and 30 deg, 4 mm and
     40 deg by default), with precision and recall at the first one dashed;
  3. how closely the key strands follow their wisps (mean and largest RMS, cm) and the clustering's
     energy (cm^2, right axis).

Usage: scripts/plot_fit.py TABLE.csv OUT.png [--title TEXT] [--width PX] [--height PX]

Uses matplotlib (Debian's python3-matplotlib) with the Agg backend: no display needed. Exits 2
naming the file, the line and the column for a table it cannot read.
"""
import argparse
import csv
import math
import re
import sys

REQUIRED = ["wisps", "key_rms_mean_cm", "key_rms_max_cm", "energy_cm2"]
DISTANCES = [("distance_mean_cm", "mean"), ("distance_median_cm", "median"),
             ("distance_p95_cm", "95th percentile"), ("hausdorff_cm", "Hausdorff")]
F1 = re.compile(r"^point_f1_([0-9.]+)mm_([0-9.]+)deg$")


class TableError(Exception):
    pass


def number(path, line, column, text):
    """The cell as a float; None for an empty cell (a fit without comparison)."""
    if text == "":
        return None
    try:
        value = float(text)
    except ValueError:
        raise TableError(f"{path}:{line}: column {column} is '{text}', not a number") from None
    if not math.isfinite(value):
        raise TableError(f"{path}:{line}: column {column} is {text}, not a finite number")
    return value


def read_table(path):
    """Rows of the fit table, sorted by K, each a dict of column -> float or None."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames
            if not header:
                raise TableError(f"{path}: empty file, not a hairgen fit table")
            missing = [c for c in REQUIRED if c not in header]
            if missing:
                raise TableError(f"{path}:1: not a hairgen fit table: no column "
                                 + ", ".join(missing))
            numeric = [c for c in header if c != "style"]
            rows = []
            for record in reader:
                line = reader.line_num
                if None in record or any(v is None for v in record.values()):
                    raise TableError(f"{path}:{line}: {len(header)} columns expected")
                rows.append({c: number(path, line, c, record[c]) for c in numeric})
    except OSError as e:
        raise TableError(f"{path}: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise TableError(f"{path}: not a hairgen fit table (byte {e.start} is not UTF-8 text)") \
            from None
    except csv.Error as e:
        raise TableError(f"{path}: not a hairgen fit table ({e})") from None
    if not rows:
        raise TableError(f"{path}: the table has no fit (a header only)")
    ks = [r["wisps"] for r in rows]
    if any(k is None for k in ks):
        raise TableError(f"{path}: a row without K (column wisps)")
    if len(set(ks)) != len(ks):
        raise TableError(f"{path}: K {sorted(k for k in ks if ks.count(k) > 1)[0]:g} appears twice")
    rows.sort(key=lambda r: r["wisps"])
    thresholds = []
    for c in header:
        m = F1.match(c)
        if m:
            thresholds.append((c, float(m.group(1)), float(m.group(2))))
    return rows, thresholds


def series(rows, column):
    """(K, value) pairs of the rows where the column has a value."""
    return [(r["wisps"], r[column]) for r in rows if r.get(column) is not None]


def plot(rows, thresholds, out, title, width, height):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dpi = 100
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(width / dpi, height / dpi), dpi=dpi)
    ks = [r["wisps"] for r in rows]
    drawn = {"distances": 0, "f1": 0}

    ax = axes[0]
    for column, label in DISTANCES:
        s = series(rows, column)
        if s:
            ax.plot([k for k, _ in s], [v for _, v in s], marker="o", label=label)
            drawn["distances"] += 1
    ax.set_ylabel("nearest-strand\ndistance (cm)")
    if drawn["distances"]:
        ax.legend(fontsize="small")
    else:
        ax.text(0.5, 0.5, "not compared (hairgen fit --no-compare)", ha="center",
                transform=ax.transAxes)

    ax = axes[1]
    for i, (column, d_mm, theta) in enumerate(thresholds):
        s = series(rows, column)
        if not s:
            continue
        ax.plot([k for k, _ in s], [v for _, v in s], marker="o",
                label=f"F1 at {d_mm:g} mm, {theta:g}°")
        drawn["f1"] += 1
        if i == 0:
            for part, style in (("precision", "--"), ("recall", ":")):
                p = series(rows, column.replace("point_f1_", f"point_{part}_"))
                if p:
                    ax.plot([k for k, _ in p], [v for _, v in p], linestyle=style,
                            color=ax.lines[-1].get_color() if part == "precision" else "grey",
                            label=f"{part} at {d_mm:g} mm, {theta:g}°")
    ax.set_ylabel("point match")
    ax.set_ylim(0.0, 1.02)
    if drawn["f1"]:
        ax.legend(fontsize="small", loc="lower right")
    else:
        ax.text(0.5, 0.5, "no point match in the table", ha="center", transform=ax.transAxes)

    ax = axes[2]
    ax.plot(ks, [r["key_rms_mean_cm"] for r in rows], marker="o", label="key strand RMS, mean")
    ax.plot(ks, [r["key_rms_max_cm"] for r in rows], marker="s", label="key strand RMS, largest")
    ax.set_ylabel("key strands (cm)")
    right = ax.twinx()
    right.plot(ks, [r["energy_cm2"] for r in rows], color="black", linestyle="--", marker="^",
               label="clustering energy")
    right.set_ylabel("energy (cm²)")
    lines = ax.get_lines() + right.get_lines()
    ax.legend(lines, [l.get_label() for l in lines], fontsize="small")
    ax.set_xlabel("wisps K")
    if len(ks) > 1 and ks[-1] / max(ks[0], 1.0) >= 8:
        ax.set_xscale("log", base=2)
    ax.set_xticks(ks)
    ax.set_xticklabels([f"{k:g}" for k in ks])
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return drawn


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("table", help="the CSV table hairgen fit writes")
    parser.add_argument("out", help="the PNG to write")
    parser.add_argument("--title", default=None, help="the plot's title (default: the table's name)")
    parser.add_argument("--width", type=int, default=900, help="pixels (default 900)")
    parser.add_argument("--height", type=int, default=1000, help="pixels (default 1000)")
    args = parser.parse_args(argv)
    if not (200 <= args.width <= 8000 and 200 <= args.height <= 8000):
        parser.error("--width and --height must be in [200, 8000] pixels")
    try:
        rows, thresholds = read_table(args.table)
    except TableError as e:
        print(f"plot_fit: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("plot_fit: matplotlib is not installed (Debian's python3-matplotlib; "
              "scripts/setup.sh installs it)", file=sys.stderr)
        return 3
    title = args.title if args.title is not None else f"hairgen fit: {args.table}"
    drawn = plot(rows, thresholds, args.out, title, args.width, args.height)
    ks = ", ".join(f"{r['wisps']:g}" for r in rows)
    print(f"plot_fit: wrote {args.out}: {len(rows)} fits (K = {ks}), {drawn['distances']} "
          f"distance curves, {drawn['f1']} F1 curves")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
