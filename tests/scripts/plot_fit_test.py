#!/usr/bin/env python3
"""scripts/plot_fit.py on the table of a real `hairgen fit --wisps 2,3`: a PNG of the size asked
for, with the curves the table has (none of the comparison's for --no-compare); tables it cannot
read refused with exit 2 naming file, line and column.

Usage: plot_fit_test.py HAIRGEN DATA_DIR FIXTURES_DIR WORK_DIR. Exits 77 (skipped) without
matplotlib."""
import os
import shutil
import struct
import subprocess
import sys

hairgen, data, fixtures, work = sys.argv[1:5]
script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "plot_fit.py")
try:
    import matplotlib  # noqa: F401
except ImportError:
    print("SKIPPED: matplotlib is not installed (Debian's python3-matplotlib; scripts/setup.sh "
          "installs it)")
    sys.exit(77)

shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def run(args, expect=0):
    p = subprocess.run(args, cwd=work, capture_output=True, text=True)
    if p.returncode != expect:
        print(p.stdout, p.stderr)
        sys.exit(f"{' '.join(args)} exited {p.returncode}, expected {expect}")
    return p


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        sys.exit(f"{path} is not a PNG")
    return struct.unpack(">II", head[16:24])


def check(condition, what):
    if not condition:
        failures.append(what)


head = os.path.join(data, "mannequin_head.obj")
run([hairgen, "generate", "--style", os.path.join(fixtures, "sweep_style.json"), "--head", head,
     "--out", "ref.hair"])
run([hairgen, "fit", "--hair", "ref.hair", "--head", head, "--wisps", "2,3", "--out", "fit.json"])
p = run([sys.executable, script, "fit.csv", "fit.png", "--width", "640", "--height", "720"])
check("wrote fit.png: 2 fits (K = 2, 3), 4 distance curves, 3 F1 curves" in p.stdout, p.stdout)
check(png_size(os.path.join(work, "fit.png")) == (640, 720), "fit.png is not 640 x 720")

# Without the comparison the table's distance and point columns are empty: only the key strand
# panel has curves.
run([hairgen, "fit", "--hair", "ref.hair", "--head", head, "--wisps", "2,3", "--no-compare",
     "--out", "plain.json"])
p = run([sys.executable, script, "plain.csv", "plain.png"])
check("2 fits (K = 2, 3), 0 distance curves, 0 F1 curves" in p.stdout, p.stdout)
check(png_size(os.path.join(work, "plain.png")) == (900, 1000), "plain.png is not 900 x 1000")

# Tables it cannot read.
with open(os.path.join(work, "fit.csv"), encoding="utf-8") as f:
    lines = f.read().splitlines()
header = lines[0].split(",")
energy = header.index("energy_cm2")
bad = lines[1].split(",")
bad[energy] = "lots"
with open(os.path.join(work, "bad.csv"), "w", encoding="utf-8") as f:
    f.write("\n".join([lines[0], ",".join(bad)] + lines[2:]) + "\n")
with open(os.path.join(work, "empty.csv"), "w", encoding="utf-8") as f:
    f.write(lines[0] + "\n")
with open(os.path.join(work, "twice.csv"), "w", encoding="utf-8") as f:
    f.write("\n".join([lines[0], lines[1], lines[1]]) + "\n")
for table, message in (("bad.csv", "bad.csv:2: column energy_cm2 is 'lots', not a number"),
                       ("empty.csv", "empty.csv: the table has no fit"),
                       ("twice.csv", "twice.csv: K 2 appears twice"),
                       ("ref.hair", "not a hairgen fit table"),
                       ("absent.csv", "absent.csv: No such file or directory")):
    p = run([sys.executable, script, table, "x.png"], expect=2)
    check(message in p.stderr, f"{table}: {p.stderr.strip()!r} lacks {message!r}")
    check(not os.path.exists(os.path.join(work, "x.png")), f"{table}: x.png was written")

if failures:
    sys.exit("\n".join(failures))
print("plot_fit: all checks passed")
