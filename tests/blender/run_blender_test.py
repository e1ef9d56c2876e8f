"""Blender reading what hairgen writes (ctest label `client`): hairgen makes the files, Blender 3.4
(Debian's `blender`, which scripts/setup.sh installs) imports them headless, a check script run
inside Blender compares what it holds with what was written.

    run_blender_test.py obj    --hairgen H --data DATA --work DIR [--blender B]
    run_blender_test.py curves --hairgen H --data DATA --work DIR [--blender B]

obj: the whole smooth demo style as OBJ (the default `--obj-lines segments`) through Blender's own
OBJ importer: every segment must arrive (check_obj_import.py; that hairgen's own reader joins the
segments back into strands, the libhair and hairgen tests check). curves: a tenth of the curly demo style as HAIR (with its --stats summary) and as
USDA in both `--usd-wisp-groups` layouts through tools/blender/import_hair_curves.py
(check_curves_import.py). Exit code 77 (ctest: skipped) with a message when there is no blender.
"""

import argparse
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SKIP = 77


def run(command, **kwargs):
    print("+ " + " ".join(command), flush=True)
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          **kwargs)
    for line in done.stdout.splitlines():
        # Blender's own start-up chatter is left out; our scripts' lines and errors are kept.
        if line and not line.startswith(("Blender 3", "Read prefs", "Blender quit")):
            print("  " + line)
    if done.returncode != 0:
        sys.exit(f"run_blender_test: FAIL: exit code {done.returncode} from {command[0]}")
    return done.stdout


def blender_check(blender, script, args):
    run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
         os.path.join(HERE, script), "--"] + args)


def test_obj(args, blender):
    style = os.path.join(args.data, "styles", "smooth_medium.json")
    w = args.work
    run([args.hairgen, "generate", "--style", style, "--out", f"{w}/smooth.obj"])
    run([args.hairgen, "generate", "--style", style, "--out", f"{w}/smooth.hair", "--stats",
         f"{w}/smooth.json"])
    blender_check(blender, "check_obj_import.py",
                  [f"{w}/smooth.obj", f"{w}/smooth.hair", f"{w}/smooth.json"])


def test_curves(args, blender):
    style = os.path.join(args.data, "styles", "curly_short.json")
    w = args.work
    common = [args.hairgen, "generate", "--style", style, "--preview", "0.1"]
    run(common + ["--out", f"{w}/curly.hair", "--stats", f"{w}/curly.json"])
    run(common + ["--out", f"{w}/curly_prims.usda", "--usd-wisp-groups", "prims"])
    run(common + ["--out", f"{w}/curly_primvar.usda", "--usd-wisp-groups", "primvar"])
    blender_check(blender, "check_curves_import.py",
                  [f"{w}/curly.hair", f"{w}/curly.json", f"{w}/curly_prims.usda",
                   f"{w}/curly_primvar.usda"])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("test", choices=["obj", "curves"])
    parser.add_argument("--hairgen", required=True)
    parser.add_argument("--data", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--blender", default=None, help="default: blender on the PATH")
    args = parser.parse_args()
    blender = args.blender or shutil.which("blender")
    if not blender or not os.access(blender, os.X_OK):
        print("run_blender_test: SKIP: no blender on the PATH (scripts/setup.sh installs "
              "Debian's blender package; or give --blender PATH)")
        return SKIP
    if os.path.isdir(args.work):
        shutil.rmtree(args.work)
    os.makedirs(args.work)
    start = time.monotonic()
    {"obj": test_obj, "curves": test_curves}[args.test](args, blender)
    print(f"run_blender_test: {args.test}: passed in {time.monotonic() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
