#!/usr/bin/env python3
"""A hairgen sweep on a Dask cluster: the runs mapped over the workers, sweep.csv's bytes.

Numbers the runs of a sweep as `hairgen sweep` does (hs.ParameterGrid), maps them over the workers
of a Dask cluster (each run one task: hs.measure_sweep_run, the module's binding of the function
hairgen runs), gathers the rows in run order and writes the table with the module's binding of
hairgen's own table writer (hs.sweep_csv_header, SweepRow.csv_line): the same bytes as the
sweep.csv of `hairgen sweep` with the same style, head, --vary, --seeds and --bins, on any number
of workers and threads. By default it starts a LocalCluster of worker processes on this machine;
--scheduler connects to a running cluster instead (a Slurm one: docs/experiments.md, "Sweeps with
Snakemake and Dask"). Run from the repository root:

    PYTHONPATH=build/dev/python /usr/bin/python3 docs/examples/dask_sweep.py \\
        --style data/styles/smooth_medium.json --vary 100.density=80:160:40 \\
        --vary 100.max_offset=0.1:0.3:0.1 --seeds 1:2 --out dask_sweep.csv

Needs Dask's distributed (Debian's python3-distributed, installed by scripts/setup.sh). Other
programs can import it and call sweep_table(client, ...) with a client of their own cluster.
"""

import argparse
import hashlib
import json
import os
import sys
import tempfile

try:
    import hairstudio as hs
except ImportError as e:
    sys.exit(f"dask_sweep: {e}; build the module (HAIR_BUILD_PYTHON) and put its folder on "
             "PYTHONPATH, e.g. PYTHONPATH=build/dev/python /usr/bin/python3 "
             "docs/examples/dask_sweep.py")
try:
    import distributed
except ImportError as e:
    sys.exit(f"dask_sweep: {e}; install Dask's distributed (Debian: apt-get install "
             "python3-distributed; scripts/setup.sh does)")


def load_inputs(spec):
    """The style, head and grid of a sweep spec (a dict of the hairgen sweep options), checked.

    The head as `hairgen sweep` finds it: the style's own (relative to the style file, in its
    units), or spec["head"] in spec["units"] (default the style's) with spec["scale"] for a
    unitless one; spec["scalp"] replaces the head's scalp in both cases.
    """
    style = hs.Style.load(spec["style"])
    if spec.get("head"):
        head = hs.Head.load(spec["head"], units=spec.get("units") or style.units,
                            scale=spec.get("scale") or style.cm_per_unit, scalp=spec.get("scalp"))
    else:
        head = style.load_head(scalp=spec.get("scalp"))
    style.validate(head)
    grid = hs.ParameterGrid(spec["vary"], spec.get("seeds", "1"))
    grid.validate(style)
    return style, head, grid


class SweepInputs(distributed.WorkerPlugin):
    """Loads a sweep's style, head and grid on each worker once, before its first run."""

    def __init__(self, name, spec):
        self.name = name
        self.spec = spec
        self.inputs = None

    def setup(self, worker):
        self.inputs = load_inputs(self.spec)


def module_on_worker():
    """Where the worker imports hairstudio from, or why it cannot."""
    try:
        import hairstudio
        return hairstudio.__file__
    except ImportError as e:
        return ImportError(str(e))


def check_workers(client):
    """Every worker imports the module: a LocalCluster's processes inherit the client's
    environment and sys.path, but workers started elsewhere (a Slurm job) have their own."""
    missing = {w: str(r) for w, r in client.run(module_on_worker).items()
               if isinstance(r, Exception)}
    if missing:
        raise RuntimeError("the hairstudio module is not importable on "
                           f"{len(missing)} worker(s) ({next(iter(missing.items()))}): set "
                           "PYTHONPATH to its folder in the workers' environment")


def measure_run(index, plugin, threads):
    """Run `index` of the sweep whose inputs the worker plugin `plugin` holds: its CSV line."""
    inputs = distributed.get_worker().plugins[plugin]
    style, head, grid = inputs.inputs
    row = hs.measure_sweep_run(style, head, grid.run(index), bins=inputs.spec["bins"],
                               threads=threads)
    return row.csv_line()


def sweep_spec(style, vary, seeds="1", bins=20, head=None, units=None, scale=None, scalp=None):
    """The options of `hairgen sweep` as a dict the workers get (paths made absolute)."""
    return {"style": os.path.abspath(style), "vary": [str(v) for v in vary], "seeds": str(seeds),
            "bins": int(bins), "head": os.path.abspath(head) if head else None, "units": units,
            "scale": scale, "scalp": os.path.abspath(scalp) if scalp else None}


def sweep_table(client, style, vary, seeds="1", bins=20, head=None, units=None, scale=None,
                scalp=None, threads=1):
    """The text of sweep.csv for this sweep, its runs computed on `client`'s workers.

    Arguments as `hairgen sweep --style --vary ... --seeds --bins [--head --units --scale
    --scalp]` takes them; `threads` is each run's thread count (0 = all cores), which changes no
    figure. Raises the module's errors (InvalidInputError naming the range, IOError naming the
    file) before any run when the inputs do not fit, and a run's error when one fails.
    """
    spec = sweep_spec(style, vary, seeds, bins, head, units, scale, scalp)
    _, _, grid = load_inputs(spec)  # the errors here, not on a worker
    # One plugin (and task keys) per sweep, so that several sweeps can share a cluster.
    name = "hairstudio-sweep-" + hashlib.sha256(
        json.dumps(spec, sort_keys=True).encode()).hexdigest()[:16]
    check_workers(client)
    plugin = SweepInputs(name, spec)
    register = getattr(client, "register_plugin", None) or client.register_worker_plugin
    register(plugin, name=name)
    futures = client.map(measure_run, range(grid.run_count), plugin=name, threads=threads,
                         key=[f"{name}-run-{i}" for i in range(grid.run_count)])
    lines = client.gather(futures)  # in run order, as sweep.csv lists them
    return hs.sweep_csv_header(grid.targets) + "".join(lines)


def write_atomically(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    fd, temp = tempfile.mkstemp(dir=folder, prefix=os.path.basename(path) + ".", suffix=".saving")
    try:
        with os.fdopen(fd, "w", newline="") as f:
            f.write(text)
        os.replace(temp, path)
    except BaseException:
        os.unlink(temp)
        raise


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--style", required=True, help="style document (JSON)")
    parser.add_argument("--head", help="head mesh (default: the style's head)")
    parser.add_argument("--units", help="the head's units (default: the style's)")
    parser.add_argument("--scale", type=float, help="cm per unit of a unitless head")
    parser.add_argument("--scalp", help="scalp file replacing the head's scalp")
    parser.add_argument("--vary", action="append", required=True,
                        help="WISP.PARAM=START:STOP:STEP or WISP.PARAM=VALUE, repeatable")
    parser.add_argument("--seeds", default="1", help="seed range A:B or A (default 1)")
    parser.add_argument("--bins", type=int, default=20, help="length histogram bins (default 20)")
    parser.add_argument("--out", required=True, help="the table to write (sweep.csv's bytes)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler (default: start "
                                            "a LocalCluster)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    parser.add_argument("--threads-per-worker", type=int, default=1,
                        help="LocalCluster threads per worker, runs at once in each (default 1)")
    parser.add_argument("--in-process", action="store_true",
                        help="LocalCluster workers as threads of this process, not processes")
    parser.add_argument("--threads", type=int, default=1,
                        help="threads of each run (0 = all cores; default 1)")
    args = parser.parse_args()

    options = (args.style, args.vary, args.seeds, args.bins, args.head, args.units, args.scale,
               args.scalp)
    try:
        load_inputs(sweep_spec(*options))  # a wrong input stops before any cluster starts
    except hs.HairError as e:
        sys.exit(f"dask_sweep: {e}")

    if args.scheduler:
        cluster = None
        client = distributed.Client(args.scheduler)
    else:
        cluster = distributed.LocalCluster(n_workers=args.workers,
                                           threads_per_worker=args.threads_per_worker,
                                           processes=not args.in_process, dashboard_address=None)
        client = distributed.Client(cluster)
    try:
        workers = len(client.scheduler_info()["workers"])
        table = sweep_table(client, *options, threads=args.threads)
    except (hs.HairError, RuntimeError) as e:
        sys.exit(f"dask_sweep: {e}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_atomically(args.out, table)
    print(f"dask_sweep: wrote {args.out}: {table.count(chr(10)) - 1} rows from {workers} workers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
