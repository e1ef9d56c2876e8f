#!/usr/bin/env python3
"""Density sweep: one wisp's density over 5 values and 3 seeds, with the hairstudio module.

Loads the built-in head and the smooth demo style, sets the density of one wisp to each value,
generates the whole style with each seed, and records per run the wisp's strand count (against
density x area, the expected count), the wisp's mean strand length, the style's total strand
count and mean length, and whether every other wisp's strands stayed bit-identical to the run
at the style's own density with the same seed. Prints a table; with matplotlib installed it
also plots the counts and mean lengths (density_sweep.png). Run from the repository root:

    PYTHONPATH=build/dev/python /usr/bin/python3 docs/examples/density_sweep.py

(see docs/python.md; `--help` lists the options).
"""

import argparse
import os
import statistics
import sys

try:
    import numpy as np
    import hairstudio as hs
except ImportError as e:
    sys.exit(f"density_sweep: {e}; build the module (HAIR_BUILD_PYTHON) and put its folder on "
             "PYTHONPATH, e.g. PYTHONPATH=build/dev/python /usr/bin/python3 "
             "docs/examples/density_sweep.py")

DENSITIES = (40.0, 80.0, 160.0, 320.0, 640.0)  # strands per cm^2
SEEDS = (1, 2, 3)


def others_unchanged(hair, baseline, wisp_id):
    """True when every wisp but `wisp_id` has the same points and lengths in both."""
    for r in baseline.wisps:
        if r.id == wisp_id:
            continue
        a = hair.wisp(r.id)
        if not (np.array_equal(hair.wisp_points(r.id), baseline.wisp_points(r.id))
                and np.array_equal(hair.lengths[a.strands], baseline.lengths[r.strands])):
            return False
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--wisp", type=int, default=100, help="id of the wisp to vary (default 100)")
    parser.add_argument("--style", default=None, help="style file (default: the smooth demo style)")
    parser.add_argument("--fraction", type=float, default=1.0,
                        help="fraction of each wisp's strands to generate, (0, 1] (default 1)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads, 0 = all")
    parser.add_argument("--plot", default="density_sweep.png",
                        help="where to save the plot when matplotlib is available")
    parser.add_argument("--no-plot", action="store_true", help="do not plot")
    args = parser.parse_args()

    head = hs.Head.load(hs.default_head_path())
    style = hs.Style.load(args.style or hs.demo_style_path("smooth_medium"))
    wisp = style.wisps.by_id(args.wisp)
    original = wisp.params.density
    print(f"head: {os.path.relpath(head.source_path)} ({head.triangle_count} triangles, "
          f"scalp {head.scalp_area_cm2:.1f} cm^2)")
    print(f"style: {style.name}, {len(style.wisps)} wisps; varying wisp {wisp.id} "
          f"(\"{wisp.name}\", density {original:g}/cm^2), fraction {args.fraction:g}")

    baselines = {seed: hs.generate(style, head, threads=args.threads, seed=seed,
                                   fraction=args.fraction) for seed in SEEDS}
    area = baselines[SEEDS[0]].wisp(wisp.id).area_cm2
    # The strands are in head units; lengths are shown in cm, whatever the head's unit.
    cm = head.cm_per_unit
    key_length = baselines[SEEDS[0]].wisp(wisp.id).key_length * cm
    print(f"wisp {wisp.id}: {area:.4f} cm^2, key strand {key_length:.3f} cm\n")

    rows = []
    for density in DENSITIES:
        wisp.params.density = density
        for seed in SEEDS:
            hair = hs.generate(style, head, threads=args.threads, seed=seed,
                               fraction=args.fraction)
            r = hair.wisp(wisp.id)
            lengths = hair.lengths[r.strands].astype(np.float64) * cm
            rows.append({
                "density": density, "seed": seed, "count": r.strand_count,
                "expected": density * area * args.fraction,
                "mean_length": lengths.mean() if len(lengths) else float("nan"),
                "total": hair.strand_count,
                "total_mean_length": float(hair.lengths.astype(np.float64).mean()) * cm,
                "others_unchanged": others_unchanged(hair, baselines[seed], wisp.id),
            })
    wisp.params.density = original

    header = (f"{'density':>8} {'seed':>4} {'strands':>7} {'expected':>9} {'mean len':>9} "
              f"{'total':>7} {'total mean':>10}  others unchanged")
    print(header)
    print("-" * len(header))
    for row in rows:
        print(f"{row['density']:8g} {row['seed']:4d} {row['count']:7d} {row['expected']:9.2f} "
              f"{row['mean_length']:9.4f} {row['total']:7d} {row['total_mean_length']:10.4f}  "
              f"{'yes' if row['others_unchanged'] else 'NO'}")
    print()
    print("per density, over the seeds: strands mean (expected), wisp mean length mean")
    for density in DENSITIES:
        these = [row for row in rows if row["density"] == density]
        print(f"{density:8g}: {statistics.mean(r['count'] for r in these):9.2f} "
              f"({these[0]['expected']:.2f}), "
              f"{statistics.mean(r['mean_length'] for r in these):.4f} cm")

    if not all(row["others_unchanged"] for row in rows):
        sys.exit("density_sweep: another wisp's strands changed, which libhair promises never "
                 "happens")

    if args.no_plot:
        return
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.ticker
    except ImportError:
        print("\n(matplotlib is not installed: no plot)")
        return
    fig, (ax_count, ax_length) = plt.subplots(1, 2, figsize=(10, 4))
    for seed in SEEDS:
        these = [row for row in rows if row["seed"] == seed]
        ax_count.plot([r["density"] for r in these], [r["count"] for r in these], "o-",
                      label=f"seed {seed}")
        ax_length.plot([r["density"] for r in these], [r["mean_length"] for r in these], "o-",
                       label=f"seed {seed}")
    ax_count.plot(DENSITIES, [d * area * args.fraction for d in DENSITIES], "k--",
                  label="density x area")
    ax_count.set(xlabel="density (strands / cm$^2$)", ylabel="strands",
                 title=f"wisp {wisp.id}: strand count")
    ax_length.set(xlabel="density (strands / cm$^2$)", ylabel="mean length (cm)",
                  title=f"wisp {wisp.id}: mean strand length")
    for ax in (ax_count, ax_length):
        ax.set_xscale("log", base=2)
        ax.set_xticks(DENSITIES, [f"{d:g}" for d in DENSITIES])
    ax_count.set_yscale("log", base=2)
    ax_count.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax_length.axhline(0.95 * key_length, color="k", linestyle="--", label="0.95 x key length")
    ax_count.legend()
    ax_length.legend()
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    print(f"\nplot: {args.plot}")


if __name__ == "__main__":
    main()
