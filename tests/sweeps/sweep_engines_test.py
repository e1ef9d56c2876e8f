#!/usr/bin/env python3
"""The sweep examples of docs/experiments.md ("Sweeps with Snakemake and Dask") against hairgen.

    sweep_engines_test.py snakemake --hairgen H --snakefile F --style S --work DIR
    sweep_engines_test.py dask --hairgen H --script docs/examples/dask_sweep.py --style S --work DIR

Each runs a 12-run sweep (wisp 100's density 80, 120, 160 x all wisps' length_sd 0.01, 0.03 x
seeds 1, 2) once with one `hairgen sweep` call and once through the engine, and requires the same
bytes. `snakemake`: the Snakefile with 3 shards on 2 cores, then every file of the sweep folder
(sweep.json, each run's row and record, sweep.csv) the single call's; a second call has nothing to
do; after deleting one run's row, the dry run plans that run's shard and the merge only, the call
rewrites that shard's files only, and the folder is the same bytes again. `dask`: the example's
table from a LocalCluster of 2 worker processes, of 2 threads in its own process with all cores a
run, and from sweep_table() on a cluster of the caller's (as the Slurm variant calls it).
Exits 77 (ctest's skip) with a message when snakemake / Dask's distributed is not installed.
"""

import argparse
import filecmp
import json
import os
import re
import shutil
import subprocess
import sys

SKIP = 77
VARY = ["100.density=80:160:40", "all.length_sd=0.01:0.03:0.02"]
SEEDS = "1:2"
RUNS = 12


def fail(message):
    sys.exit(f"FAILED: {message}")


def run(command, cwd, env=None):
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        fail(f"{' '.join(command)}: exit {done.returncode}\n{done.stdout}\n{done.stderr}")
    return done.stdout + done.stderr


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def hairgen_sweep(args, folder):
    """One `hairgen sweep` call, in `folder`, writing `folder`/sweep."""
    command = [args.hairgen, "sweep", "--style", args.style, "--seeds", SEEDS, "--out", "sweep",
               "--jobs", "2"]
    for v in VARY:
        command += ["--vary", v]
    out = run(command, fresh(folder))
    if f"wrote sweep/sweep.csv: {RUNS} rows" not in out:
        fail(f"hairgen sweep did not write its {RUNS} rows:\n{out}")
    return os.path.join(folder, "sweep")


def same_bytes(a, b):
    if not filecmp.cmp(a, b, shallow=False):
        fail(f"{a} and {b} differ")


def sweep_files(folder):
    """The sweep folder's files (relative paths), without the workflow's logs."""
    found = []
    for root, _, files in os.walk(folder):
        for f in files:
            path = os.path.relpath(os.path.join(root, f), folder)
            if not path.startswith("logs" + os.sep):
                found.append(path)
    return sorted(found)


def same_folder(a, b):
    files = sweep_files(a)
    if files != sweep_files(b):
        fail(f"{a} and {b} hold other files:\n{files}\n{sweep_files(b)}")
    for f in files:
        same_bytes(os.path.join(a, f), os.path.join(b, f))
    return len(files)


def job_counts(dry_run_output):
    """{rule: jobs} from the table of `snakemake --dry-run --quiet`, {} when nothing is to do."""
    counts = {}
    for line in dry_run_output.splitlines():
        m = re.fullmatch(r"(\w+)\s+(\d+)(\s+\d+\s+\d+)?", line.strip())
        if m and m.group(1) != "total":
            counts[m.group(1)] = int(m.group(2))
    return counts


def test_snakemake(args):
    snakemake = shutil.which("snakemake")
    if snakemake is None:
        print("SKIPPED: snakemake is not installed (Debian's snakemake; scripts/setup.sh installs "
              "it)")
        return SKIP
    one = hairgen_sweep(args, os.path.join(args.work, "one"))

    work = fresh(os.path.join(args.work, "snakemake"))
    with open(os.path.join(work, "config.yaml"), "w") as f:
        json.dump({"hairgen": args.hairgen, "style": args.style, "vary": VARY, "seeds": SEEDS,
                   "shards": 3, "jobs": 1, "out": "sweep"}, f)  # JSON is YAML
    base = [snakemake, "--snakefile", args.snakefile, "--directory", work,
            "--configfile", os.path.join(work, "config.yaml")]
    folder = os.path.join(work, "sweep")

    # The whole workflow: 3 shards and the merge.
    out = run(base + ["--cores", "2"], work)
    for k in (1, 2, 3):
        if f"rule shard_{k}:" not in out:
            fail(f"snakemake did not run shard {k}:\n{out}")
    same_bytes(os.path.join(folder, "sweep.csv"), os.path.join(one, "sweep.csv"))
    files = same_folder(folder, one)
    print(f"snakemake, 3 shards on 2 cores: the {files} files of the sweep folder (sweep.csv, "
          f"sweep.json, {RUNS} rows and records) are one hairgen sweep's bytes")

    counts = job_counts(run(base + ["--cores", "2", "--dry-run", "--quiet"], work))
    if counts:
        fail(f"a finished workflow still plans jobs: {counts}")

    # Resuming: run 4 is in shard 2 (4 % 3 == 1). Only shard 2 and the merge run again.
    runs = os.path.join(folder, "runs")
    before = {f: os.stat(os.path.join(runs, f)) for f in os.listdir(runs)}
    os.remove(os.path.join(runs, "00004.csv"))
    counts = job_counts(run(base + ["--cores", "2", "--dry-run", "--quiet"], work))
    if counts != {"all": 1, "merge": 1, "shard_2": 1}:
        fail(f"after deleting run 4's row the dry run plans {counts}, expected shard_2, merge and "
             "all once each")
    out = run(base + ["--cores", "2"], work)
    if "rule shard_1:" in out or "rule shard_3:" in out or "rule shard_2:" not in out:
        fail(f"the rerun did not run shard 2 alone:\n{out}")
    for f, st in before.items():
        now = os.stat(os.path.join(runs, f))
        rewritten = (now.st_ino, now.st_mtime_ns) != (st.st_ino, st.st_mtime_ns)
        in_shard_2 = int(f.split(".")[0]) % 3 == 1
        if rewritten != in_shard_2:
            fail(f"runs/{f}: {'rewritten' if rewritten else 'kept'} by the rerun, which should "
                 f"{'rerun' if in_shard_2 else 'keep'} it")
    same_folder(folder, one)
    print("snakemake, run 4's row deleted: the rerun ran shard 2 (runs 1, 4, 7, 10) and the merge "
          "only, the other shards' files untouched, the folder the same bytes again")
    return 0


def test_dask(args):
    try:
        import distributed
    except ImportError:
        print("SKIPPED: Dask's distributed is not installed (Debian's python3-distributed; "
              "scripts/setup.sh installs it)")
        return SKIP
    table = os.path.join(hairgen_sweep(args, os.path.join(args.work, "one")), "sweep.csv")
    work = fresh(os.path.join(args.work, "dask"))
    example = [sys.executable, args.script, "--style", args.style, "--seeds", SEEDS]
    for v in VARY:
        example += ["--vary", v]

    out = run(example + ["--out", "processes.csv", "--workers", "2"], work)
    if f"{RUNS} rows from 2 workers" not in out:
        fail(f"dask_sweep.py did not run on 2 workers:\n{out}")
    same_bytes(os.path.join(work, "processes.csv"), table)
    print(f"dask, LocalCluster of 2 worker processes: the {RUNS}-row table is hairgen's sweep.csv")

    run(example + ["--out", "threads.csv", "--in-process", "--workers", "1",
                   "--threads-per-worker", "2", "--threads", "0"], work)
    same_bytes(os.path.join(work, "threads.csv"), table)
    print("dask, 1 worker of 2 threads in the client's process, all cores a run: the same bytes")

    # As the Slurm variant does: import the example and hand it a client of one's own cluster.
    sys.path.insert(0, os.path.dirname(os.path.abspath(args.script)))
    import dask_sweep
    with distributed.LocalCluster(n_workers=3, threads_per_worker=1,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        text = dask_sweep.sweep_table(client, args.style, VARY, SEEDS)
    with open(table, newline="") as f:
        if text != f.read():
            fail("sweep_table() on a cluster of 3 worker processes differs from sweep.csv")
    print("dask, sweep_table() on the caller's cluster of 3 worker processes: the same text")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("engine", choices=["snakemake", "dask"])
    parser.add_argument("--hairgen", required=True)
    parser.add_argument("--style", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--snakefile")
    parser.add_argument("--script")
    args = parser.parse_args()
    args.work = os.path.abspath(args.work)
    args.style = os.path.abspath(args.style)
    args.script = args.script and os.path.abspath(args.script)
    return test_snakemake(args) if args.engine == "snakemake" else test_dask(args)


if __name__ == "__main__":
    sys.exit(main())
