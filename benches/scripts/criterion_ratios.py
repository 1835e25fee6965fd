#!/usr/bin/env python3
"""Reads the medians of the last `render` or `geometry` criterion run from a target directory and
prints the ratios docs/benchmarks.md quotes: wavefront/loop paths per second (render), Radiant /
Embree and Radiant / obvhs rays per second at 1 thread (geometry).

usage: criterion_ratios.py TARGET_DIR render|geometry|geometry-table
Run it after each bench run (criterion keeps only the last run's estimates per benchmark).
`geometry-table` prints the markdown table of docs/benchmarks.md from a full `geometry` run:
Mrays/s per engine and thread count (2^20 rays an iteration), and build Mtris/s per builder."""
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
    for scene in ["cornell-box", "veach-mis", "cornell-box-independent", "veach-mis-independent"]:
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


RAYS = 1 << 20
TRIANGLES = {"sphere100k": 99_372, "terrain1m": 1_002_528}
ENGINES = ["radiant", "radiant_cwbvh", "radiant_scalar", "obvhs", "embree"]


def geometry_table(root):
    """Markdown rows: mesh, ray set, threads, Mrays/s per engine, Radiant / obvhs, Radiant / Embree."""
    rows = ["| mesh | ray set | threads | " + " | ".join(ENGINES) + " | Radiant / obvhs | Radiant / Embree |",
            "|---|---|---|" + "---:|" * (len(ENGINES) + 2)]
    for mesh in ["cornell", "sphere100k", "terrain1m"]:
        for rays in ["primary", "incoherent", "shadow"]:
            group = f"geometry_{mesh}_{rays}"
            if not os.path.isdir(os.path.join(root, group)):
                continue
            threads = sorted({t for e in os.listdir(os.path.join(root, group))
                              for t in os.listdir(os.path.join(root, group, e))})
            for t in threads:
                m = {e: median(root, group, e, t) for e in ENGINES}
                rate = {e: RAYS / v * 1e3 if v else None for e, v in m.items()}
                cells = [f"{rate[e]:.2f}" if rate[e] else "" for e in ENGINES]
                ratio = lambda e: f"{rate['radiant'] / rate[e]:.2f}×" if rate[e] and rate["radiant"] else ""
                rows.append(f"| {mesh} | {rays} | {t} | " + " | ".join(cells) + f" | {ratio('obvhs')} | {ratio('embree')} |")
    rows += ["", "| mesh | builder | median | Mtris/s |", "|---|---|---:|---:|"]
    for mesh, n in TRIANGLES.items():
        group = os.path.join(root, f"geometry_build_{mesh}")
        if not os.path.isdir(group):
            continue
        for b in sorted(os.listdir(group)):
            v = median(root, f"geometry_build_{mesh}", b)
            if v:
                rows.append(f"| {mesh} | {b} | {v / 1e6:.1f} ms | {n / v * 1e3:.2f} |")
    return rows


if __name__ == "__main__":
    modes = {"render": render, "geometry": geometry, "geometry-table": geometry_table}
    if len(sys.argv) != 3 or sys.argv[2] not in modes:
        sys.exit(__doc__)
    root = os.path.join(sys.argv[1], "criterion")
    out = modes[sys.argv[2]](root)
    print("\n".join(out) if sys.argv[2] == "geometry-table" else " | ".join(out))
