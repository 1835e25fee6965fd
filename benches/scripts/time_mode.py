#!/usr/bin/env python3
"""How many spp `radiant render --time T` reaches, against `--spp N` that took T seconds.

Usage (from the repository root, after `cargo build --release -p radiant-cli`):

    python3 benches/scripts/time_mode.py SCENE [--spp 64] [--runs 2] [-- EXTRA RADIANT FLAGS]
    python3 benches/scripts/time_mode.py ../shared/references/cornell-box/scene_v3.xml \
        --spp 64 -- -D resx=256 -D resy=256 --threads 2

Each run renders `--spp N`, reads the seconds Radiant prints for it (rendering only, without
scene loading), renders `--time` with those seconds, and prints both spp and the ratio
spp(time) / N, with each render's CPU seconds (user + system) beside its wall seconds. The
target is a ratio of at least 0.97. On a shared machine the load swings between the two
renders of a run move the ratio both ways: take the median over several runs, and look at the
CPU seconds to see whether both renders got the same share (the last column, spp per CPU
second of --time over that of --spp, is the load-robust view). Not run by CI.
"""

import argparse
import re
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
LINE = re.compile(r"^(\d+) spp.*?, ([0-9.]+) s, ([0-9.]+) Mpaths/s", re.M)


def render(radiant, scene, budget, extra, out):
    cmd = [str(radiant), "render", str(scene), *budget, *extra, "--quiet", "--out", str(out)]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    run = subprocess.run(cmd, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if run.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({run.returncode}): {run.stderr.strip()}")
    m = LINE.search(run.stdout)
    if not m:
        sys.exit(f"cannot read radiant's summary line from {run.stdout!r}")
    return int(m.group(1)), float(m.group(2)), float(m.group(3)), cpu, " ".join(cmd)


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("scene", type=Path)
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--runs", type=int, default=2)
    p.add_argument("--radiant", type=Path, default=REPO / "target" / "release" / "radiant")
    a = p.parse_args(argv)
    print("| run | --spp | seconds | Mpaths/s | CPU s | --time | spp reached | seconds | Mpaths/s "
          "| CPU s | ratio | ratio per CPU s |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    ratios = []
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "time_mode.exr"
        for run in range(1, a.runs + 1):
            n, seconds, mpaths, cpu, cmd = render(
                a.radiant, a.scene, ["--spp", str(a.spp)], extra, out)
            if run == 1:
                print(f"$ {cmd}", file=sys.stderr)
            t = f"{seconds:.3f}"
            m, t_seconds, t_mpaths, t_cpu, _ = render(
                a.radiant, a.scene, ["--time", t], extra, out)
            ratios.append(m / n)
            print(f"| {run} | {n} | {seconds:.2f} | {mpaths:.3f} | {cpu:.1f} | {t} | {m} "
                  f"| {t_seconds:.2f} | {t_mpaths:.3f} | {t_cpu:.1f} | {m / n:.3f} "
                  f"| {(m / t_cpu) / (n / cpu):.3f} |", flush=True)
    print(f"\nratio spp(--time) / spp(--spp) over {len(ratios)} runs: median "
          f"{statistics.median(ratios):.3f}, min {min(ratios):.3f}, max {max(ratios):.3f}")


if __name__ == "__main__":
    main()
