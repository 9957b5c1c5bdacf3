#!/usr/bin/python3
"""tec-eval --render's automatic view, chosen on development shapes and reported on held-out ones.

A render should show the target and the run: the rule (lib/tec/plot/render_figure.cpp,
choose_view) looks along the direction, of 42 spread over the sphere and the least-spread
axis, from which most of the target's mass and of the path's positions is in front (half
each). tec 0.1's rule looked along the least-spread axis: a band, a tube or a strip is then
seen end-on and shows a ring. For each shape: a tec-synth capture with a disk target off its
middle, a 300-step tec-cover run from a start across the shape, both rules' renders, and what
each shows (tec-eval --render --json: visible_target_share, visible_path_share; the old rule
is given as --view along the least-spread axis, computed here as tec does).

Development (the rule was settled on these): a cylinder band, a hemisphere dome, a strip.
Held out (reported, not tuned on): a torus, a saddle, a box corner, a sphere, a plate, and the
authors' cup and plate when ../shared/data is there.

  bench/render_view_study.py --bin build/tools [--data ../shared/data] [--work DIR]
Exit 1 when the rule shows less than --min-share of target and path on a development shape.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"render_view_study: skipped: {e}")
    sys.exit(77)

DEV = [("cylinder band", ["--shape", "cylinder", "--radius", "0.03", "--height", "0.2"], "0.03,0,0.1,0.03", "0,0.03,0.1"),
       ("hemisphere dome", ["--shape", "hemisphere", "--radius", "0.05"], "0.03,0,-0.04,0.02", "-0.03,0,-0.04"),
       ("strip", ["--shape", "strip"], "0.05,0,0,0.02", "-0.05,0,0")]
HELD = [("torus", ["--shape", "torus"], "0.07,0,0,0.02", "-0.07,0,0"),
        ("saddle", ["--shape", "saddle"], "0.05,0.05,0,0.03", "-0.05,-0.05,0"),
        ("box corner", ["--shape", "corner"], "0.05,0,0.05,0.03", "0,0.05,0.05"),
        ("sphere", ["--shape", "sphere"], "0,0,0.05,0.02", "0,0,-0.05"),
        ("plate", ["--shape", "square"], "0.05,0.05,0,0.03", "-0.05,-0.05,0")]


def sh(args):
    return subprocess.run(args, check=True, stdout=subprocess.PIPE, text=True).stdout


def least_spread(points):
    c = points - points.mean(0)
    w, v = np.linalg.eigh(c.T @ c)
    return v[:, 0]


def study(tools, name, ply, disk, start, work):
    stem = os.path.join(work, name.replace(" ", "_"))
    sh([f"{tools}/tec-laplace", ply, "--eigs", "60", "-o", stem + ".l.h5", "-q"])
    sh([f"{tools}/tec-target", stem + ".l.h5", "--disk", disk, "-o", stem + ".t.h5", "-q"])
    sh([f"{tools}/tec-cover", stem + ".t.h5", "--start", start, "--steps", "300", "--max-start-distance", "1", "-o", stem + ".c.h5", "-q"])
    with h5py.File(stem + ".c.h5", "r") as f:
        axis = least_spread(f["/points"][...])
    out = {}
    for rule, extra in (("new", []), ("old", ["--view", ",".join(repr(float(x)) for x in axis)])):
        j = json.loads(sh([f"{tools}/tec-eval", stem + ".c.h5", "--render", f"{stem}.{rule}.png", "--json"] + extra))["render"]
        out[rule] = (j["visible_target_share"], j["visible_path_share"])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "../../shared/data"))
    ap.add_argument("--work")
    ap.add_argument("--min-share", type=float, default=0.9)
    ap.add_argument("--quick", action="store_true", help="one development and one held-out shape")
    a = ap.parse_args()
    tools = os.path.abspath(a.bin)
    work = a.work or tempfile.mkdtemp(prefix="tec-view-study-")
    os.makedirs(work, exist_ok=True)
    dev, held = (DEV[:1], HELD[:1]) if a.quick else (DEV, HELD)
    rows, failed = [], []
    for part, shapes in (("dev", dev), ("held", held)):
        for name, opts, disk, start in shapes:
            ply = os.path.join(work, name.replace(" ", "_") + ".ply")
            sh([f"{tools}/tec-synth", "-n", "3000", "--seed", "1", "-o", ply, "-q"] + opts)
            r = study(tools, name, ply, disk, start, work)
            rows.append((part, name, r))
            if part == "dev" and min(r["new"]) < a.min_share:
                failed.append(name)
    if not a.quick and os.path.exists(os.path.join(a.data, "cup_X.ply")):
        for name, cloud in (("the authors' cup", "cup_X"), ("the authors' plate", "plate_shapes")):
            stem = os.path.join(work, cloud)
            sh([f"{tools}/tec-laplace", os.path.join(a.data, cloud + ".ply"), "--voxel", "0.003", "--eigs", "60", "-o", stem + ".l.h5", "-q"])
            sh([f"{tools}/tec-target", stem + ".l.h5", "--red-full", "-o", stem + ".t.h5", "-q"])
            sh([f"{tools}/tec-cover", stem + ".t.h5", "--starts", os.path.join(a.data, cloud + ".starts.csv"), "--steps", "300",
                "-o", stem + ".c.h5", "-q"])
            with h5py.File(stem + ".c.h5", "r") as f:
                axis = least_spread(f["/points"][...])
            r = {}
            for rule, extra in (("new", []), ("old", ["--view", ",".join(repr(float(x)) for x in axis)])):
                j = json.loads(sh([f"{tools}/tec-eval", stem + ".c.h5", "--render", f"{stem}.{rule}.png", "--json"] + extra))["render"]
                r[rule] = (j["visible_target_share"], j["visible_path_share"])
            rows.append(("held", name, r))
    print("| set | shape | target shown, new rule | path shown, new rule | target shown, least spread (tec 0.1) | path shown, least spread |")
    print("|---|---|---:|---:|---:|---:|")
    for part, name, r in rows:
        print(f"| {part} | {name} | {r['new'][0]:.2f} | {r['new'][1]:.2f} | {r['old'][0]:.2f} | {r['old'][1]:.2f} |")
    print(f"\nrenders in {work}")
    if failed:
        sys.exit(f"render_view_study: the automatic view shows less than {a.min_share} of the target or path on {', '.join(failed)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
