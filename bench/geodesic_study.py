#!/usr/bin/python3
"""tec-geodesic's accuracy against analytic distances, its convergence, and its time.

Development (the heat time t = 3 h² was chosen on these): an open cylinder (radius 5 cm,
height 10 cm, unrolled) and a 0.2 m plane from a point off its centre. Held out: a sphere
(radius 5 cm, great circles) and a hemisphere (a bowl with a rim, from a point on its side).
Mean relative error over the points more than 1 cm (the sphere and bowl: a tenth of the
radius) from the source, at 2,500, 10,000 and 40,000 uniform points. Then the time of the
heat method at --timing-points (default 100,000) against the Laplacian's own (tec-laplace,
the same cloud), alternating, --repeats times: the issue asks no more than the Laplacian.

  bench/geodesic_study.py --bin build/tools [--quick] [--timing-points N] [--repeats R]
Exit 1 when a development surface at 10,000 points is off by more than --max-error (1 %).
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"geodesic_study: skipped: {e}")
    sys.exit(77)

R = 0.05


def exact_cylinder(p, s):
    dphi = np.abs(np.remainder(np.arctan2(p[:, 1], p[:, 0]) - math.atan2(s[1], s[0]) + math.pi, 2 * math.pi) - math.pi)
    return np.hypot(R * dphi, p[:, 2] - s[2]), 0.01


def exact_plane(p, s):
    return np.linalg.norm(p - s, axis=1), 0.01


def exact_sphere(p, s):
    c = (p @ s) / (np.linalg.norm(p, axis=1) * np.linalg.norm(s))
    return R * np.arccos(np.clip(c, -1, 1)), 0.1 * R


CASES = [("cylinder", "dev", ["--shape", "cylinder", "--radius", "0.05", "--height", "0.1"], "0.05,0,0.05", exact_cylinder),
         ("plane", "dev", ["--shape", "square", "--size", "0.2"], "0.05,0.03,0", exact_plane),
         ("sphere", "held out", ["--shape", "sphere", "--radius", "0.05"], "0,0,0.05", exact_sphere),
         ("hemisphere", "held out", ["--shape", "hemisphere", "--radius", "0.05"], "0.05,0,-0.01", exact_sphere)]


def sh(args):
    return subprocess.run(args, check=True, stdout=subprocess.PIPE, text=True).stdout


def error(tools, work, shape, n, source, exact):
    ply, out = os.path.join(work, f"{shape[1]}_{n}.ply"), os.path.join(work, f"g_{shape[1]}_{n}.h5")
    sh([f"{tools}/tec-synth", "-o", ply, "-n", str(n), "-q"] + shape)
    sh([f"{tools}/tec-geodesic", ply, "--from", source, "-o", out, "-q"])
    with h5py.File(out, "r") as f:
        p = f["/points"][...]
        d = f["/fields/geodesic_distance"][...] if "/fields/geodesic_distance" in f else f["/geodesic_distance"][...]
    s = p[np.argmin(np.linalg.norm(p - np.array([float(x) for x in source.split(",")]), axis=1))]
    e, near = exact(p, s)
    far = e > near
    return float(np.mean(np.abs(d[far] - e[far]) / e[far])), float(np.mean((d[far] - e[far]) / e[far]))


def timing(tools, work, n, repeats):
    ply = os.path.join(work, f"time_{n}.ply")
    sh([f"{tools}/tec-synth", "-o", ply, "-n", str(n), "--shape", "sphere", "-q"])
    lap, heat, whole = [], [], []
    for _ in range(repeats):  # alternating, the same cloud
        j = json.loads(sh([f"{tools}/tec-laplace", ply, "-o", os.path.join(work, "l.h5"), "--json", "-q"]))
        lap.append(j["timings"]["laplacian_s"])
        j = json.loads(sh([f"{tools}/tec-geodesic", ply, "--from", "0,0,0.05", "-o", os.path.join(work, "g.h5"), "--json", "-q"]))
        heat.append(j["timings"]["factorize_s"] + j["timings"]["solve_s"])
        whole.append(j["timings"]["total_s"])
    return lap, heat, whole


def spread(v):
    return f"{statistics.median(v):.3f} s ({min(v):.3f}–{max(v):.3f})"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--work")
    ap.add_argument("--quick", action="store_true", help="the development surfaces at 10,000 points, timing at 10,000")
    ap.add_argument("--timing-points", type=int, default=100000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--max-error", type=float, default=0.01)
    a = ap.parse_args()
    tools = os.path.abspath(a.bin)
    work = a.work or tempfile.mkdtemp(prefix="tec-geodesic-study-")
    os.makedirs(work, exist_ok=True)
    sizes = [10000] if a.quick else [2500, 10000, 40000]
    cases = CASES[:2] if a.quick else CASES
    failed = []
    print("| surface | set | " + " | ".join(f"{n:,} points" for n in sizes) + " |")
    print("|---|---|" + "---|" * len(sizes))
    for name, kind, shape, source, exact in cases:
        cells = []
        for n in sizes:
            mean, signed = error(tools, work, shape, n, source, exact)
            cells.append(f"{100 * mean:.2f} % ({100 * signed:+.2f} %)")
            if kind == "dev" and n == 10000 and mean > a.max_error:
                failed.append(f"{name}: {100 * mean:.2f} % at 10,000 points")
        print(f"| {name} | {kind} | " + " | ".join(cells) + " |")
    print("\nmean relative error (signed mean in brackets: negative is short)")
    n = 10000 if a.quick else a.timing_points
    lap, heat, whole = timing(tools, work, n, 1 if a.quick else a.repeats)
    print(f"\n{n:,} points: the Laplacian (tec-laplace) {spread(lap)}; the heat method after it (two factorizations, "
          f"two solves, the faces) {spread(heat)}; tec-geodesic's whole run {spread(whole)}")
    if failed:
        print("geodesic_study: over --max-error on a development surface: " + "; ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
