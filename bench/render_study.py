#!/usr/bin/python3
"""How large tec-eval --render's splats must be, chosen on a development set and reported on
surfaces set aside beforehand; and what a render costs, against an older tec-eval in the same run.

A splat is a disk of radius SPLAT x the point's distance to its 3rd nearest neighbour (capped at
3 mean spacings). Too small and the background shows through between points ("speckle"); too
large and the surface's edges and details blur. The rule: the smallest factor whose speckle is
under 0.1 % on every development surface. Speckle = background pixels enclosed by the surface
within 4 pt in all four directions, over the surface's pixels, read from the PNG (cairo).

  bench/render_study.py --bin build/tools [--data ../shared/data] [--old-bin OLD/tools] [--quick]

Prints a Markdown table per set and the timings; exit 0. Exit 77 when the tools are missing.
"""
import argparse
import ctypes
import ctypes.util
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

# Chosen before looking: development (what the default was first drawn on) and held out.
DEV = [
    ("hemisphere", ["--shape", "hemisphere", "-n", "3000"]),
    ("cylinder", ["--shape", "cylinder", "-n", "3000"]),
]
HELD = [
    ("disk-uneven-8", ["--shape", "disk", "-n", "3000", "--sampling", "uneven", "--uneven-ratio", "8"]),
    ("sphere-1cm", ["--shape", "sphere", "-n", "2000", "--radius", "0.01"]),
    ("sphere-10m", ["--shape", "sphere", "-n", "5000", "--radius", "10"]),
    ("torus", ["--shape", "torus", "-n", "4000"]),
    ("saddle-noisy", ["--shape", "saddle", "-n", "3000", "--noise", "0.0005", "--outliers", "0.01"]),
    ("bowl-holes", ["--shape", "hemisphere", "-n", "3000", "--holes", "5"]),
    ("cup-partial", ["--shape", "cylinder", "-n", "6000", "--radius", "0.04", "--view", "-1,0,0", "--noise", "0.0005"]),
    ("corner", ["--shape", "corner", "-n", "3000"]),
    ("plate-lattice", ["--shape", "square", "-n", "2500", "--sampling", "regular"]),
]
CAPTURES = [("cup", "cup_X.ply"), ("plate", "plate_shapes.ply")]


def sh(args, **kw):
    r = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"render_study: {' '.join(args)} failed ({r.returncode}): {r.stderr.strip()}")
    return r.stdout


def first_point(tools, cloud, work):
    xyz = os.path.join(work, "first.xyz")
    sh([f"{tools}/tec-convert", cloud, "-o", xyz, "-q"])
    with open(xyz) as f:
        for line in f:
            v = line.split()
            if len(v) >= 3 and not line.startswith("#"):
                return ",".join(v[:3])
    sys.exit(f"render_study: {cloud}: no points")


def coverage_run(tools, name, cloud, work, voxel=None):
    """A short coverage run on the cloud: what tec-eval --render draws."""
    base = os.path.join(work, name)
    lap = [f"{tools}/tec-laplace", cloud, "-o", base + ".h5", "-q"]
    if voxel:
        lap += ["--voxel", str(voxel)]
    sh(lap)
    sh([f"{tools}/tec-eigs", base + ".h5", "-k", "20", "-o", base + ".eigs.h5", "-q"])
    sh([f"{tools}/tec-target", base + ".eigs.h5", "--red-full", "-o", base + ".target.h5", "-q"])
    start = first_point(tools, base + ".h5", work)
    sh([f"{tools}/tec-cover", base + ".target.h5", "--start", start, "--steps", "30", "-o", base + ".cover.h5", "-q"])
    return base + ".cover.h5"


class Png:
    """Reads a PNG through libcairo (what wrote it): width, height, and RGB at (x, y)."""

    lib = None

    def __init__(self, path):
        if Png.lib is None:
            Png.lib = ctypes.CDLL(ctypes.util.find_library("cairo") or "libcairo.so.2")
            for f, res in [("cairo_image_surface_create_from_png", ctypes.c_void_p), ("cairo_image_surface_get_data", ctypes.c_void_p),
                           ("cairo_image_surface_get_width", ctypes.c_int), ("cairo_image_surface_get_height", ctypes.c_int),
                           ("cairo_image_surface_get_stride", ctypes.c_int), ("cairo_surface_status", ctypes.c_int)]:
                getattr(Png.lib, f).restype = res
                getattr(Png.lib, f).argtypes = [ctypes.c_char_p] if f.endswith("from_png") else [ctypes.c_void_p]
            Png.lib.cairo_surface_destroy.argtypes = [ctypes.c_void_p]
        s = Png.lib.cairo_image_surface_create_from_png(path.encode())
        if Png.lib.cairo_surface_status(s) != 0:
            sys.exit(f"render_study: {path}: not a PNG cairo can read")
        self.w, self.h = Png.lib.cairo_image_surface_get_width(s), Png.lib.cairo_image_surface_get_height(s)
        stride = Png.lib.cairo_image_surface_get_stride(s)
        raw = ctypes.string_at(Png.lib.cairo_image_surface_get_data(s), stride * self.h)
        Png.lib.cairo_surface_destroy(s)
        # ARGB32/RGB24 little-endian: B G R A per pixel; ink is anything not near white.
        px = np.frombuffer(raw, dtype=np.uint8).reshape(self.h, stride)[:, :4 * self.w].reshape(self.h, self.w, 4)
        self.ink = px[:, :, :3].min(axis=2) < 235


def enclosed(ink, reach, axis):
    """Where ink lies within `reach` pixels on both sides along axis."""
    c = np.cumsum(ink, axis=axis, dtype=np.int32)
    pad = [(0, 0), (0, 0)]
    pad[axis] = (reach + 1, reach)
    c = np.pad(c, pad, mode="edge")
    c[(slice(None),) * axis + (slice(0, reach + 1),)] = 0  # nothing before the first pixel
    n = ink.shape[axis]
    take = lambda a, b: c[(slice(None),) * axis + (slice(a, a + n),)] - c[(slice(None),) * axis + (slice(b, b + n),)]
    before = take(reach, 0) > 0           # ink in (x - reach - 1, x - 1]
    after = take(2 * reach + 1, reach + 1) > 0  # ink in [x + 1, x + reach]
    return before & after


def speckle(png, box, reach):
    """Background pixels in box with ink within `reach` px on all four sides (gaps between
    splats, not the surface's own holes, which are wider), over the surface's pixels."""
    x0, y0, x1, y1 = box
    ink = png.ink[y0:y1, x0:x1]
    hole = ~ink & enclosed(ink, reach, 0) & enclosed(ink, reach, 1)
    return float(hole.sum()) / max(int(ink.sum()), 1), int(ink.sum())


def render(tools, run, out, splat=None, extra=()):
    args = [f"{tools}/tec-eval", run, "--render", out, "--title", " ", "--json"] + list(extra)
    if splat is not None:
        args += ["--splat", str(splat)]
    t = time.perf_counter()
    summary = json.loads(sh(args))
    return time.perf_counter() - t, summary


def page_box(dpi):
    """The cloud's area of the page (3.5 x 3 in, --font-size 8): no colour bar, title, legend."""
    px = dpi / 72.0
    font = 8
    W, H = 252 * px, 216 * px
    return (int(1.2 * font * px), int(2.2 * font * px), int(W - 6.5 * font * px), int(H - 1.3 * font * px)), px


def study(tools, runs, factors, work, dpi):
    """Speckle per surface and factor (None: tec-eval's default, as shipped)."""
    box, px = page_box(dpi)
    table = {}
    for name, run in runs:
        for f in factors:
            png = os.path.join(work, f"{name}-{f or 'default'}.png")
            render(tools, run, png, f, ["--dpi", str(dpi)])
            table[(name, f)] = speckle(Png(png), box, max(1, round(4 * px)))[0]
    return table


def print_table(title, names, factors, table):
    print(f"\n{title}: speckle (% of the surface's pixels) by --splat\n")
    print("| surface | " + " | ".join(f"{f:g}" for f in factors) + " |")
    print("|---|" + "---:|" * len(factors))
    for n in names:
        print(f"| {n} | " + " | ".join(f"{100 * table[(n, f)]:.3f}" for f in factors) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="build/tools")
    ap.add_argument("--old-bin", help="an older build's tools folder: timed against --bin, alternating")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data"))
    ap.add_argument("--factors", default="0.4,0.5,0.6,0.7,0.8,0.9,1.0,1.2")
    ap.add_argument("--dpi", type=int, default=300, help="of the study's PNGs (tec-eval's default)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--timing-points", default="1000,100000,1000000", help="synthetic sphere sizes timed")
    ap.add_argument("--quick", action="store_true", help="one development and two held-out surfaces, no timing beyond 10k points")
    ap.add_argument("--max-speckle", type=float, help="exit 1 when tec-eval's default leaves more than this %% on a surface")
    ap.add_argument("--max-speckle-dev", type=float,
                    help="exit 1 when tec-eval's default leaves more than this %% on a development surface (the rule: 0.1)")
    a = ap.parse_args()
    tools = os.path.abspath(a.bin)
    if not os.access(f"{tools}/tec-eval", os.X_OK):
        print(f"render_study: skipped: no {tools}/tec-eval", file=sys.stderr)
        sys.exit(77)
    factors = [float(x) for x in a.factors.split(",")]
    dev, held = (DEV[:1], HELD[:2]) if a.quick else (DEV, HELD)
    with tempfile.TemporaryDirectory() as work:
        runs = {}
        for name, opts in dev + held:
            cloud = os.path.join(work, name + ".ply")
            sh([f"{tools}/tec-synth"] + opts + ["--target", "x", "--seed", "1", "-o", cloud, "-q"])
            runs[name] = coverage_run(tools, name, cloud, work)
        captures = []
        if not a.quick:
            for name, file in CAPTURES:
                path = os.path.join(a.data, file)
                if os.path.exists(path):
                    runs[name] = coverage_run(tools, name, path, work, voxel=0.003)
                    captures.append(name)
                else:
                    print(f"render_study: {path} absent: {name} left out", file=sys.stderr)
        dev_names = [n for n, _ in dev]
        held_names = [n for n, _ in held] + captures
        t_dev = study(tools, [(n, runs[n]) for n in dev_names], factors, work, a.dpi)
        chosen = next((f for f in factors if all(t_dev[(n, f)] < 1e-3 for n in dev_names)), factors[-1])
        t_held = study(tools, [(n, runs[n]) for n in held_names], factors, work, a.dpi)
        print_table("Development", dev_names, factors, t_dev)
        print(f"\nChosen on development: --splat {chosen:g} (smallest with speckle < 0.1 % on each)")
        print_table("Held out", held_names, factors, t_held)
        worst = max(held_names, key=lambda n: t_held[(n, chosen)])
        print(f"\nHeld out at {chosen:g}: worst {worst} {100 * t_held[(worst, chosen)]:.3f} %; "
              f"surfaces over 0.1 %: {[n for n in held_names if t_held[(n, chosen)] >= 1e-3]}")
        shipped = study(tools, [(n, runs[n]) for n in dev_names + held_names], [None], work, a.dpi)
        print("\ntec-eval's default (no --splat): " + ", ".join(f"{n} {100 * shipped[(n, None)]:.3f} %" for n in dev_names + held_names))
        failed = [n for n in dev_names + held_names if a.max_speckle is not None and 100 * shipped[(n, None)] > a.max_speckle]
        failed += [n for n in dev_names if a.max_speckle_dev is not None and 100 * shipped[(n, None)] > a.max_speckle_dev]

        # Time: a whole tec-eval --render (read the run, normals, depth buffer, PNG at 300 dpi).
        sizes = [int(x) for x in a.timing_points.split(",")]
        if a.quick:
            sizes = [s for s in sizes if s <= 10000] or [1000]
        print("\nRender time, tec-eval --render at 3.5 x 3 in, 300 dpi (s, median and range of", a.repeats, "runs)\n")
        head = "| points | this build |" + (" older build | ratio this/older (range) |" if a.old_bin else "")
        print(head)
        print("|---:|---:|" + ("---:|---:|" if a.old_bin else ""))
        for n in sizes:
            cloud = os.path.join(work, f"t{n}.ply")
            sh([f"{tools}/tec-synth", "--shape", "sphere", "-n", str(n), "--target", "x", "-o", cloud, "-q"])
            run = coverage_run(tools, f"t{n}", cloud, work)
            new, old = [], []
            for _ in range(a.repeats):  # alternating, so a busy spell hits both
                new.append(render(tools, run, os.path.join(work, "t.png"))[0])
                if a.old_bin:
                    t = time.perf_counter()
                    sh([f"{os.path.abspath(a.old_bin)}/tec-eval", run, "--render", os.path.join(work, "o.png"), "-q"])
                    old.append(time.perf_counter() - t)
            line = f"| {n} | {statistics.median(new):.3f} ({min(new):.3f}–{max(new):.3f}) |"
            if old:
                ratios = [x / y for x, y in zip(new, old)]
                line += f" {statistics.median(old):.3f} ({min(old):.3f}–{max(old):.3f}) | {statistics.median(ratios):.2f} ({min(ratios):.2f}–{max(ratios):.2f}) |"
            print(line)
    cpu = subprocess.run(["sh", "-c", "lscpu | sed -n 's/^Model name: *//p'"], stdout=subprocess.PIPE, text=True).stdout.strip()
    print(f"\nCPU: {cpu}; load average at the end: {os.getloadavg()[0]:.2f}")
    if failed:
        sys.exit(f"render_study: the default leaves more speckle than allowed (--max-speckle {a.max_speckle}, "
                 f"--max-speckle-dev {a.max_speckle_dev}) on {', '.join(failed)}")


if __name__ == "__main__":
    main()
