#!/usr/bin/env python3
"""Reads the medians of the last `render` or `geometry` criterion run from a target directory and
prints the ratios docs/benchmarks.md quotes: wavefront/loop paths per second (render), Radiant /
Embree and Radiant / obvhs rays per second at 1 thread (geometry).

usage: criterion_ratios.py TARGET_DIR render|geometry
Run it after each bench run (criterion keeps only the last run's estimates per benchmark)."""
import json
import os
import sys


def median(root, *parts):
    path = os.path.join(root, *parts, "new", "estimates.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"]


def render(root):
    out = []
    for scene in ["cornell-box", "veach-mis"]:
        loop = median(root, f"render_{scene}_1-thread", "loop")
        wave = median(root, f"render_{scene}_1-thread", "wavefront")
        if loop is None or wave is None:
            out.append(f"{scene}: missing")
            continue
        out.append(f"{scene} loop {loop / 1e6:.2f} ms wavefront {wave / 1e6:.2f} ms ratio {loop / wave:.3f}")
    return out


def geometry(root):
    out = []
    for mesh in ["sphere100k", "terrain1m"]:
        for rays in ["primary", "incoherent", "shadow"]:
            group = f"geometry_{mesh}_{rays}"
            t = {e: median(root, group, e, "1t") for e in ["radiant", "embree", "obvhs"]}
            if t["radiant"] is None or t["embree"] is None:
                out.append(f"{mesh}/{rays}: missing")
                continue
            line = f"{mesh}/{rays} radiant/embree {t['embree'] / t['radiant']:.3f}"
            if t["obvhs"] is not None:
                line += f" radiant/obvhs {t['obvhs'] / t['radiant']:.2f}"
            out.append(line)
    return out


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[2] not in ("render", "geometry"):
        sys.exit(__doc__)
    root = os.path.join(sys.argv[1], "criterion")
    print(" | ".join(render(root) if sys.argv[2] == "render" else geometry(root)))
