#!/usr/bin/env python3
"""Radiant against Mitsuba 3 on one Mitsuba XML scene, side by side in one run.

Usage (from the repository root, after `cargo build --release -p radiant-cli`):

    pip install mitsuba==3.9.1            # pulls in drjit and numpy
    apt-get install -y libllvm19          # the llvm_ad_rgb variant needs LLVM (Debian 12)
    python3 benches/scripts/vs_mitsuba.py ../shared/references/cornell-box/scene_v3.xml \
        -D resx=256 -D resy=256 -D spp=256 \
        --reference ../shared/references/cornell-box/mitsuba-256.exr
    python3 benches/scripts/vs_mitsuba.py ../shared/data/veach-mis/scene_v3.xml \
        -D resx=320 -D resy=180 -D spp=256 --make-reference 16384 --reference-seconds 900

What it does, in this order:
1. The reference: `--reference FILE.exr`, or the one cached for this XML (content digest),
   these -D values and resolution under `target/vs_mitsuba/` (outside git), or, with
   `--make-reference N`, a new one: Mitsuba renders N spp in passes of at most 256 spp
   (seeds 1000, 1001, ...) and averages them in f64; `--reference-seconds S` stops it after the
   pass that crosses S seconds (S counts the reference's render time over all its runs).
   The passes so far are kept in a `.partial.npz`, so an interrupted reference continues where
   it stopped, and a cached reference with fewer spp than asked for is continued (from its
   mean times its spp). `reference.json` beside it records its spp and seconds. Without any
   reference the relMSE columns are left out.
2. Mitsuba (variant `llvm_ad_rgb`, `--threads` threads, default 2) loads the scene, renders a
   4-spp warm-up that compiles the kernels, then renders `spp` with seed `--seed`. Timed: the
   second render only (`mi.render` + `dr.eval` + `dr.sync_thread`), so scene loading and JIT
   compilation are excluded. The load and the warm-up are printed separately.
3. Radiant (`--radiant`, default target/release/radiant) renders the same XML with the same -D
   values at `--threads` threads: once with `--spp spp` (equal spp: its printed seconds and
   paths/s, which exclude scene loading and the BVH build) and once with `--time` = Mitsuba's
   seconds (equal time). `--integrator` and `--sampler` pass Radiant's flags through (default:
   Radiant's defaults).
4. It keeps the three images and `run.json` in `target/vs_mitsuba/runs/SCENE-DATE/`, and
   `--score RUN_DIR...` rescores them later (say, against a longer reference). It prints a
   Markdown table: per renderer seconds, spp and Mpaths/s at equal spp, and at equal
   time the spp reached and relMSE = mean((a-b)^2/(b^2+1e-2)) against the reference (b), plain
   and trimmed (the worst 0.1% of pixels by per-pixel relMSE left out), and Radiant / Mitsuba.

Mitsuba-side pitfalls of Bitterli's `scene_v3.xml` files that this handles:
- their <default> values are 1024x1024 (or 1280x720) and 64 spp: resx, resy and spp are always
  passed as -D values to both renderers, and `mi.render(spp=...)` is given the spp as well;
- relative mesh paths (`models/*.obj`) resolve against the XML's folder, so the XML is loaded
  by its absolute path;
- `dr.set_thread_count(1)` deadlocks in drjit 1.5 (Mitsuba 3.9.1): at least 2 threads;
- `DRJIT_LIBLLVM_PATH` must point at libLLVM before drjit is imported (set to Debian's
  libLLVM 19 if unset);
- `mi.render` reuses the same seed unless told: every pass of a reference gets its own seed;
- Radiant's EXR carries extra channels (variance, sample count, exact moments): R, G and B are
  picked by name from `mi.Bitmap`.

Not run by CI: it needs Mitsuba and takes minutes.
"""

import argparse
import hashlib
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")

import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402
import numpy as np  # noqa: E402

mi.set_variant("llvm_ad_rgb")

REPO = Path(__file__).resolve().parents[2]
CACHE = REPO / "target" / "vs_mitsuba"
REFERENCE_PASS_SPP = 256
WARMUP_SPP = 4


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("xml", type=Path, help="the Mitsuba 3 XML scene")
    p.add_argument("-D", dest="defines", action="append", default=[], metavar="KEY=VALUE",
                   help="an XML <default> parameter (resx, resy, spp, ...), for both renderers")
    p.add_argument("--threads", type=int, default=2, help="threads of both renderers (>= 2)")
    p.add_argument("--seed", type=int, default=100,
                   help="seed of both measured renders (default 100: the references' passes "
                        "use seeds 0-31, ../shared's Cornell box, and 1000 on)")
    p.add_argument("--reference", type=Path, help="a converged reference EXR")
    p.add_argument("--make-reference", type=int, metavar="SPP",
                   help="render (and cache) a Mitsuba reference of SPP spp if none is cached")
    p.add_argument("--reference-seconds", type=float, default=None,
                   help="stop the reference after the pass that crosses this many seconds")
    p.add_argument("--reference-only", action="store_true",
                   help="only find or make the reference, then stop")
    p.add_argument("--score", type=Path, nargs="+", metavar="RUN_DIR",
                   help="only rescore earlier runs' images against the (current) reference")
    p.add_argument("--radiant", type=Path, default=REPO / "target" / "release" / "radiant")
    p.add_argument("--integrator", help="Radiant's --integrator (default: Radiant's default)")
    p.add_argument("--sampler", choices=["independent", "sobol"],
                   help="Radiant's --sampler (default: Radiant's default, independent)")
    a = p.parse_args()
    if a.threads < 2:
        p.error("--threads must be at least 2 (dr.set_thread_count(1) deadlocks)")
    defines = {}
    for d in a.defines:
        key, sep, value = d.partition("=")
        if not sep or not key:
            p.error(f"-D {d!r}: expected KEY=VALUE")
        defines[key] = value
    for key in ("resx", "resy", "spp"):
        if key not in defines:
            p.error(f"give -D {key}=... (the XML's own default is not what you want to time)")
    a.defines = defines
    a.xml = a.xml.resolve()
    return a


def load_scene(xml, defines):
    return mi.load_file(str(xml), **{k: str(v) for k, v in defines.items()})


def render_mitsuba(scene, spp, seed):
    """One Mitsuba render; returns (H x W x 3 float64 image, seconds)."""
    start = time.perf_counter()
    image = mi.render(scene, spp=spp, seed=seed)
    dr.eval(image)
    dr.sync_thread()
    seconds = time.perf_counter() - start
    return np.array(image, dtype=np.float64)[:, :, :3], seconds


def read_rgb(path):
    """R, G, B of an EXR (by channel name) as an H x W x 3 float64 array."""
    bitmap = mi.Bitmap(str(path))
    names = [f.name for f in bitmap.struct_()]
    pixels = np.array(bitmap, dtype=np.float64)
    if pixels.ndim == 2:
        pixels = pixels[:, :, None]
    try:
        index = [names.index(c) for c in ("R", "G", "B")]
    except ValueError:
        sys.exit(f"{path}: no R, G, B channels (has {names})")
    return pixels[:, :, index]


def write_rgb(path, image):
    mi.Bitmap(image.astype(np.float32), mi.Bitmap.PixelFormat.RGB).write(str(path))


def reference_path(xml, defines):
    """The cache file of this XML content and these -D values (spp left out)."""
    key = hashlib.sha256(xml.read_bytes())
    for k in sorted(defines):
        if k != "spp":
            key.update(f"{k}={defines[k]};".encode())
    name = f"{xml.parent.name}-{defines['resx']}x{defines['resy']}-{key.hexdigest()[:12]}"
    return CACHE / name / "reference.exr"


def make_reference(args, path):
    """Renders the reference in passes, resumable from its .partial.npz."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_suffix(".partial.npz")
    defines = dict(args.defines, spp=str(REFERENCE_PASS_SPP))
    scene = load_scene(args.xml, defines)
    total, spp_done, seconds = None, 0, 0.0
    info_path = path.with_suffix(".json")
    if path.exists() and info_path.exists():
        info = json.loads(info_path.read_text())
        spp_done, seconds = int(info["spp"]), float(info["seconds"])
        total = read_rgb(path) * spp_done
        print(f"reference: continuing {path} at {spp_done} spp", file=sys.stderr)
    if partial.exists():
        saved = np.load(partial)
        total, spp_done, seconds = saved["sum"], int(saved["spp"]), float(saved["seconds"])
        print(f"reference: continuing {partial} at {spp_done} spp", file=sys.stderr)
    target = args.make_reference
    while spp_done < target:
        if args.reference_seconds is not None and seconds >= args.reference_seconds:
            break
        n = min(REFERENCE_PASS_SPP, target - spp_done)
        image, dt = render_mitsuba(scene, n, 1000 + spp_done // REFERENCE_PASS_SPP)
        total = image * n if total is None else total + image * n
        spp_done += n
        seconds += dt
        np.savez(partial.with_suffix(".tmp.npz"), sum=total, spp=spp_done, seconds=seconds)
        os.replace(partial.with_suffix(".tmp.npz"), partial)
        print(f"reference: {spp_done} spp, {seconds:.0f} s", file=sys.stderr, flush=True)
    write_rgb(path, total / spp_done)
    info = {"spp": spp_done, "seconds": round(seconds, 1), "xml": str(args.xml),
            "defines": {k: v for k, v in args.defines.items() if k != "spp"}, "mitsuba": mi.__version__, "variant": mi.variant(),
            "threads": args.threads, "pass_spp": REFERENCE_PASS_SPP}
    info_path.write_text(json.dumps(info, indent=1) + "\n")
    if partial.exists():
        partial.unlink()
    return path


def find_reference(args):
    """(path, description) of the reference, or (None, why not)."""
    if args.reference:
        return args.reference, str(args.reference)
    path = reference_path(args.xml, args.defines)
    info_path = path.with_suffix(".json")
    have = json.loads(info_path.read_text()) if info_path.exists() else None
    if have is None or not path.exists():
        if args.make_reference is None:
            return None, "none (give --reference or --make-reference SPP)"
        make_reference(args, path)
    elif args.make_reference is not None and have["spp"] < args.make_reference and (
            args.reference_seconds is None or have["seconds"] < args.reference_seconds):
        make_reference(args, path)
    info = json.loads(info_path.read_text())
    return path, f"{path.relative_to(REPO)} (Mitsuba, {info['spp']} spp)"


LINE = re.compile(r"^(\d+) spp.*?, ([0-9.]+) s, ([0-9.]+) Mpaths/s", re.M)


def render_radiant(args, out, budget):
    """Runs `radiant render`; returns (spp, seconds, Mpaths/s) from its last line."""
    cmd = [str(args.radiant), "render", str(args.xml)]
    for k, v in args.defines.items():
        cmd += ["-D", f"{k}={v}"]
    cmd += budget + ["--threads", str(args.threads), "--seed", str(args.seed), "--quiet",
                     "--out", str(out)]
    if args.integrator:
        cmd += ["--integrator", args.integrator]
    if args.sampler:
        cmd += ["--sampler", args.sampler]
    print("$ " + " ".join(cmd), file=sys.stderr, flush=True)
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"radiant failed ({run.returncode}): {run.stderr.strip()}")
    m = LINE.search(run.stdout)
    if not m:
        sys.exit(f"cannot read radiant's summary line from: {run.stdout!r}")
    return int(m.group(1)), float(m.group(2)), float(m.group(3))


def rel_mse(image, reference):
    """(plain, trimmed) relMSE: mean over pixels and channels of (a-b)^2/(b^2+1e-2), and the
    same without the 0.1% of pixels with the largest per-pixel value."""
    if image.shape != reference.shape:
        sys.exit(f"image {image.shape} and reference {reference.shape} differ in size")
    per_pixel = ((image - reference) ** 2 / (reference ** 2 + 1e-2)).mean(axis=2).ravel()
    keep = per_pixel.size - int(np.ceil(per_pixel.size * 1e-3))
    trimmed = np.sort(per_pixel)[:keep].mean()
    return per_pixel.mean(), trimmed


def print_table(run, reference, ref_note):
    """The Markdown table of one run (`run.json` in its folder), scored against `reference`."""
    r = run
    folder = Path(r["folder"])
    errors = []
    if reference is not None:
        errors.append(rel_mse(read_rgb(folder / "mitsuba.exr"), reference))
        errors.append(rel_mse(read_rgb(folder / "radiant-time.exr"), reference))
    print(f"\n{r['xml']}, {r['defines']['resx']}x{r['defines']['resy']}, {r['threads']} threads, "
          f"seed {r['seed']}, {r['date']}; reference: {ref_note}\n")
    print("| renderer | equal spp: seconds | spp | Mpaths/s | equal time: seconds | spp "
          "| relMSE | relMSE trimmed 0.1% |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    rows = [(f"Mitsuba {r['mitsuba']} {r['variant']}", r["mitsuba_seconds"], r["spp"],
             r["mitsuba_mpaths"], r["mitsuba_seconds"], r["spp"]),
            (f"Radiant {r['integrator']}, {r.get('sampler', 'independent')}", r["radiant_spp_seconds"], r["radiant_spp"],
             r["radiant_mpaths"], r["radiant_time_seconds"], r["radiant_time_spp"])]
    for i, (name, s1, n1, mp, s2, n2) in enumerate(rows):
        err = ("%.3e | %.3e" % errors[i]) if errors else "- | -"
        print(f"| {name} | {s1:.2f} | {n1} | {mp:.3f} | {s2:.2f} | {n2} | {err} |")
    ratio = f"{r['radiant_mpaths'] / r['mitsuba_mpaths']:.2f}"
    if errors:
        ratio += (f" | | | {errors[1][0] / errors[0][0]:.2f} | "
                  f"{errors[1][1] / errors[0][1]:.2f}")
    else:
        ratio += " | | | - | -"
    print(f"| Radiant / Mitsuba | | | {ratio} |")


def main():
    args = parse_args()
    dr.set_thread_count(args.threads)
    spp = int(args.defines["spp"])
    pixels = int(args.defines["resx"]) * int(args.defines["resy"])
    ref_path, ref_note = find_reference(args)
    if args.reference_only:
        print(f"reference: {ref_note}")
        return
    reference = read_rgb(ref_path) if ref_path else None
    if args.score:
        for folder in args.score:
            print_table(json.loads((folder / "run.json").read_text()), reference, ref_note)
        return

    if not args.radiant.exists():
        sys.exit(f"{args.radiant} not found: cargo build --release -p radiant-cli")
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    work = CACHE / "runs" / f"{args.xml.parent.name}-{stamp}"
    work.mkdir(parents=True, exist_ok=True)

    start = time.perf_counter()
    scene = load_scene(args.xml, args.defines)
    load_seconds = time.perf_counter() - start
    _, warmup_seconds = render_mitsuba(scene, WARMUP_SPP, args.seed + 1)
    mitsuba_image, mitsuba_seconds = render_mitsuba(scene, spp, args.seed)
    del scene
    write_rgb(work / "mitsuba.exr", mitsuba_image)
    print(f"mitsuba: load {load_seconds:.2f} s, warm-up {WARMUP_SPP} spp {warmup_seconds:.2f} s, "
          f"{spp} spp {mitsuba_seconds:.2f} s", file=sys.stderr)

    r_spp, r_spp_seconds, r_mpaths = render_radiant(
        args, work / "radiant-spp.exr", ["--spp", str(spp)])
    r_time_spp, r_time_seconds, _ = render_radiant(
        args, work / "radiant-time.exr", ["--time", f"{mitsuba_seconds:.3f}"])

    run = {"folder": str(work), "xml": str(args.xml), "defines": args.defines,
           "threads": args.threads, "seed": args.seed, "date": stamp, "spp": spp,
           "mitsuba": mi.__version__, "variant": mi.variant(),
           "mitsuba_load_seconds": load_seconds, "mitsuba_warmup_seconds": warmup_seconds,
           "mitsuba_seconds": mitsuba_seconds,
           "mitsuba_mpaths": pixels * spp / mitsuba_seconds / 1e6,
           "integrator": args.integrator or "wavefront (default)",
           "sampler": args.sampler or "sobol (default)",
           "radiant_spp": r_spp, "radiant_spp_seconds": r_spp_seconds,
           "radiant_mpaths": r_mpaths, "radiant_time_spp": r_time_spp,
           "radiant_time_seconds": r_time_seconds}
    (work / "run.json").write_text(json.dumps(run, indent=1) + "\n")
    print_table(run, reference, ref_note)
    print(f"\n(images and run.json in {work}; rescore with --score {work})")


if __name__ == "__main__":
    main()
