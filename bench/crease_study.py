#!/usr/bin/python3
"""Machined parts with sharp creases, as clouds and as meshes with uneven triangles: tec-cover's
default against spectral multiscale coverage (SMC) on the same eigenbasis.

The surfaces were fixed before any run on them (issue 34's held-out discipline). Development
(the multiscale controller's exact-heat gradient at τ₀/2 was chosen on it):
  box cloud          a 10 × 10 × 6 cm block, 6,000 points, a 1 cm tool, three 1.5 cm disks (top,
                     two sides, one near the bottom crease)
Held out (reported, not tuned on):
  box mesh           the same block as a closed mesh of triangles graded 6:1 along every axis
  step cloud         a stepped block 12 × 12 × 6 cm (half lowered to 3 cm: convex creases and a
                     concave one), 8,000 points, three disks (upper top by the riser, lower top,
                     across the riser)
  step mesh          the same as a mesh graded 8:1, about 6,500 vertices (the issue's CAD mesh)
  can cloud          a cylinder with its caps (r 4 cm, h 8 cm), 6,000 points, disks across the
                     top rim, on the side and on the bottom
  can mesh           the same as a mesh graded 6:1 (rings of the caps: fans of slivers)
  box capture        the block seen from one side and above (open rims and creases), noise 0.3 mm
  large block        60 × 60 × 20 cm, 60,000 points, a 2 cm tool (some 750 footprints), four
                     10 cm disks on four faces, 5,000 steps
Added after the first run, so not blind: the step mesh and the can mesh with their faces
sampled every 2 mm (tec-convert --sample-faces), the remedy tec-laplace names when a mesh's
vertex areas vary more than 100:1 (the can's caps: fans of slivers, 244:1).
A second held-out set, fixed on 2026-12-24 before any run and after the crease rule and its
constants were frozen (blind: nothing was changed after its first run):
  rounded, fillet 4 mm   the box with every edge a 4 mm fillet (smaller than the 1 cm tool: a
                         crease at the tool's scale, though smooth), 6,000 points, the box's disks
  rounded, fillet 2 cm   the same with 2 cm fillets (wider than the tool), 8,000 points
  step capture           the stepped block seen from one side and above (-0.4,0.3,-1), noise
                         0.5 mm, disks on the upper top, the lower top, the riser and a side
  channel                an open U profile 20 cm long, floor 6 cm, walls 5 cm (two concave
                         creases, open rims), 8,000 points, disks on the floor and both walls
  plate, 10,000 footprints  a 1 m square, 250,000 points, a 5.6 mm tool, six 8 cm disks (three
                         overlapping in one corner, three far apart), 30,000 steps (--large only)
Five starts each (points spread through the cloud's order); 1,500 steps unless said. Per
variant: the share of starts reaching ε_p ≤ 0.6, the final ε_p (mean), the time to 0.6
(median), the share of steps at a crease (the points within r_a/2 of the agent have normals
more than 30° apart: the issue's measure), the largest share of steps *held* at a crease (at
one, moved less than r_a in the stall window's 50 steps around, and ε no lower at the window's
end), and the largest share of steps an open edge held the agent.

  bench/crease_study.py --bin build/tools [--quick] [--large] [--only NAME] [--work DIR]
Exit 1 when, on the development surface, the default reaches ε_p ≤ 0.6 from fewer starts
than SMC, or an agent is held at a crease on more than 5 % of its steps.
"""
import argparse
import math
import os
import statistics
import sys
import tempfile

try:
    import h5py
    import numpy as np
    from scipy.spatial import cKDTree
except ImportError as e:
    print(f"crease_study: skipped: {e}")
    sys.exit(77)
from coverage_study import cover, prepare, reached_summary, slug

BOX = ["--shape", "box", "--size", "0.1", "--height", "0.06"]
BOX_DISKS = ["0,0,0.06,0.015", "0.05,0.02,0.03,0.015", "-0.02,-0.05,0.02,0.015"]
STEP = ["--shape", "step", "--size", "0.12", "--height", "0.06"]
STEP_DISKS = ["-0.015,0,0.06,0.015", "0.035,0.025,0.03,0.015", "0,-0.03,0.045,0.012"]
CAN = ["--shape", "can", "--radius", "0.04", "--height", "0.08"]
CAN_DISKS = ["0.03,0,0.08,0.015", "-0.04,0,0.03,0.015", "0,0.02,0,0.015"]
ROUNDED = ["--shape", "rounded", "--size", "0.1", "--height", "0.06"]
LARGE = ["--shape", "box", "--size", "0.6", "--height", "0.2", "-n", "60000"]
LARGE_DISKS = ["0,0,0.2,0.1", "0.3,0.1,0.1,0.1", "-0.15,-0.3,0.1,0.1", "0.1,-0.1,0,0.1"]
# name, set, tec-synth options, tool radius, disks, steps[, faces sampled at (m)]
SURFACES = [
    ("box cloud", "dev", BOX + ["-n", "6000"], 0.01, BOX_DISKS, 1500),
    ("box mesh", "held out", BOX + ["-n", "6000", "--mesh", "--sampling", "uneven", "--uneven-ratio", "6"], 0.01, BOX_DISKS, 1500),
    ("step cloud", "held out", STEP + ["-n", "8000"], 0.01, STEP_DISKS, 1500),
    ("step mesh", "held out", STEP + ["-n", "6500", "--mesh", "--sampling", "uneven", "--uneven-ratio", "8"], 0.01, STEP_DISKS, 1500),
    ("can cloud", "held out", CAN + ["-n", "6000"], 0.01, CAN_DISKS, 1500),
    ("can mesh", "held out", CAN + ["-n", "6000", "--mesh", "--sampling", "uneven", "--uneven-ratio", "6"], 0.01, CAN_DISKS, 1500),
    ("box capture", "held out", BOX + ["-n", "6000", "--view", "0.5,0.5,-1", "--noise", "0.0003"], 0.01,
     ["0,0,0.06,0.015", "-0.05,0,0.03,0.015", "0.02,-0.05,0.02,0.015"], 1500),
    ("large block", "held out", LARGE, 0.02, LARGE_DISKS, 5000),
    ("step mesh, faces sampled", "after", STEP + ["-n", "6500", "--mesh", "--sampling", "uneven", "--uneven-ratio", "8"], 0.01,
     STEP_DISKS, 1500, 0.002),
    ("can mesh, faces sampled", "after", CAN + ["-n", "6000", "--mesh", "--sampling", "uneven", "--uneven-ratio", "6"], 0.01,
     CAN_DISKS, 1500, 0.002),
    ("rounded, fillet 4 mm", "held out 2", ROUNDED + ["--radius", "0.004", "-n", "6000"], 0.01, BOX_DISKS, 1500),
    ("rounded, fillet 2 cm", "held out 2", ROUNDED + ["--radius", "0.02", "-n", "8000"], 0.01, BOX_DISKS, 1500),
    ("step capture", "held out 2", STEP + ["-n", "8000", "--view", "-0.4,0.3,-1", "--noise", "0.0005"], 0.01,
     ["-0.03,0,0.06,0.015", "0.035,0.025,0.03,0.015", "0,-0.02,0.045,0.012", "-0.03,-0.06,0.03,0.015"], 1500),
    ("channel", "held out 2", ["--shape", "channel", "--size", "0.2", "--width", "0.06", "--height", "0.05", "-n", "8000"], 0.01,
     ["0,0.05,0,0.015", "-0.03,-0.05,0.03,0.015", "0.03,0,0.04,0.015"], 1500),
    ("plate, 10,000 footprints", "large", ["--shape", "square", "--size", "1", "-n", "250000"], 0.0056,
     ["-0.3,-0.3,0,0.08", "-0.22,-0.3,0,0.08", "-0.26,-0.22,0,0.08", "0.3,0.3,0,0.08", "0.35,-0.3,0,0.08", "-0.3,0.35,0,0.08"], 30000),
]
VARIANTS = [("default", []), ("SMC", ["--controller", "smc"])]
WINDOW = 50


class Creases:
    """Where a cloud has a crease at the tool's scale: the points within r_a/2 of a place have
    normals more than 30° apart (any pair; tested against their mean, half the angle)."""

    def __init__(self, stem, radius):
        with h5py.File(stem + ".t.h5", "r") as f:
            self.p, self.n = f["/points"][...], f["/normals"][...]
        self.tree, self.r = cKDTree(self.p), radius

    def at(self, x):
        out = np.zeros(len(x), bool)
        for k, idx in enumerate(self.tree.query_ball_point(x, self.r / 2)):
            if len(idx) < 2:
                continue
            n = self.n[idx] * np.sign(self.n[idx] @ self.n[idx[0]])[:, None]
            m = n.mean(0)
            m /= np.linalg.norm(m) or 1
            out[k] = (n @ m).min() < math.cos(math.radians(15))
        return out


def run(tools, stem, creases, start, radius, steps, extra, tag):
    out, s, e = cover(tools, stem, start, radius, steps, extra, tag)
    with h5py.File(out, "r") as f:
        x, eps = f["/cover/projected"][:, 0, :], f["/cover/epsilon"][...]
    at = creases.at(x)
    # Held: at a crease, within r_a of where it was half a window before and after, and ε no
    # lower at the window's end than at its start (covering a target that lies across a crease
    # keeps an agent there too, but ε falls while it does).
    held = np.zeros(len(x), bool)
    for t in range(len(x)):
        a, b = max(0, t - WINDOW // 2), min(len(x) - 1, t + WINDOW // 2)
        held[t] = (at[t] and b - a == WINDOW and eps[b] >= eps[a] and
                   np.linalg.norm(x[a:b + 1] - x[t], axis=1).max() < radius)
    return {"eps": e["epsilon_p_final"], "t06": e.get("time_to_goal_s"), "at": at.mean(), "held": held.mean(),
            "edge": s["edge_stop_share"]}


def row(name, kind, variant, rs):
    return (f"| {name} | {kind} | {variant} | {reached_summary(rs)} | {100 * statistics.mean(r['at'] for r in rs):.1f} % | "
            f"{100 * max(r['held'] for r in rs):.1f} % | {100 * max(r['edge'] for r in rs):.1f} % |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--work")
    ap.add_argument("--quick", action="store_true", help="the development surface and the step mesh, two starts, 600 steps")
    ap.add_argument("--only", help="surfaces whose name contains this")
    ap.add_argument("--large", action="store_true", help="also the 10,000-footprint plate (some 10 minutes)")
    a = ap.parse_args()
    tools = os.path.abspath(a.bin)
    work = a.work or tempfile.mkdtemp(prefix="tec-crease-study-")
    os.makedirs(work, exist_ok=True)
    surfaces = [s for s in SURFACES if s[0] in ("box cloud", "step mesh")] if a.quick else [s for s in SURFACES if a.large or s[1] != "large"]
    if a.only:
        surfaces = [s for s in surfaces if a.only in s[0]]
    print("| surface | set | variant | ε_p ≤ 0.6 | final ε_p | time to 0.6 (s) | at a crease | held at a crease (max) | edge held (max) |")
    print("|---|---|---|---|---|---|---|---|---|")
    failed = []
    for name, kind, synth, radius, disks, steps, *sample in surfaces:
        stem, starts = prepare(tools, work, name, synth, radius, disks, sample=sample[0] if sample else 0)
        creases = Creases(stem, radius)
        if a.quick:
            starts, steps = starts[:2], 600
        reached, held = {}, {}
        for variant, extra in VARIANTS:
            rs = [run(tools, stem, creases, s, radius, steps, extra, slug(variant, k)) for k, s in enumerate(starts)]
            reached[variant], held[variant] = sum(r["eps"] <= 0.6 for r in rs), max(r["held"] for r in rs)
            print(row(name, kind, variant, rs), flush=True)
        if kind == "dev" and (reached["default"] < reached["SMC"] or held["default"] > 0.05):
            failed.append(name)
    if failed:
        print("crease_study: on " + ", ".join(failed) + " the default reached 0.6 from fewer starts than SMC or was held at a crease",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
