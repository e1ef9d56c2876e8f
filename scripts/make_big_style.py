#!/usr/bin/env python3
"""Writes a style with N wisps on the built-in head, for timing `hairgen validate` and style
loading at scale (scripts/bench_validate.sh). Not for committing: 1M wisps is about 600 MB.

Each wisp is the demo style smooth_medium's wisp number i % 394 under a new id and name, cut to
its first TRIANGLES triangles and CONTROL_POINTS control points (default 4 and 4): real
positions, frames and triangles, so the reader and the validation do all their checks, in a file
that stays within a few hundred bytes per wisp. Many wisps share a triangle (the head's scalp has
6,176), which the format allows.
"""

import argparse
import json
import os
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("wisps", type=int, help="number of wisps")
    parser.add_argument("out", help="the style file to write")
    parser.add_argument("--triangles", type=int, default=4, help="triangles per wisp (at most)")
    parser.add_argument("--control-points", type=int, default=4,
                        help="control points per wisp (at most, at least 2)")
    args = parser.parse_args()
    if args.wisps < 1 or args.triangles < 1 or args.control_points < 2:
        parser.error("need at least 1 wisp, 1 triangle and 2 control points")

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    demo_path = os.path.join(root, "data", "styles", "smooth_medium.json")
    with open(demo_path, encoding="utf-8") as f:
        demo = json.load(f)
    # The head path is relative to the style file: point it at the repository's head.
    out_dir = os.path.dirname(os.path.abspath(args.out))
    demo["head"]["path"] = os.path.relpath(os.path.join(root, "data", "mannequin_head.obj"),
                                           out_dir)
    demo["name"] = "big_%d" % args.wisps

    templates = []
    for w in demo["wisps"]:
        t = dict(w)
        t["triangles"] = w["triangles"][: args.triangles]
        t["control_points"] = w["control_points"][: args.control_points]
        templates.append(t)

    # Written wisp by wisp: the document never exists whole in this process.
    head = dict(demo)
    head["wisps"] = []
    opening = json.dumps(head, indent=1)
    cut = opening.rindex("[]")
    with open(args.out, "w", encoding="utf-8") as out:
        out.write(opening[:cut] + "[\n")
        for i in range(args.wisps):
            w = dict(templates[i % len(templates)])
            w["id"] = i
            w["name"] = "wisp %d" % i
            w["seed"] = i + 1
            out.write(json.dumps(w, separators=(",", ":")))
            out.write(",\n" if i + 1 < args.wisps else "\n")
        out.write("]" + opening[cut + 2:])
        out.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
