"""What the coverage studies (transit_study.py, crease_study.py) share: running the tools on a
surface, one coverage run with its figures, and a Markdown row per surface and variant."""
import json
import os
import statistics
import subprocess


def sh(args):
    return subprocess.run(args, check=True, stdout=subprocess.PIPE, text=True).stdout


def prepare(tools, work, name, synth, radius, disks, starts=5, eigs=100, sample=0):
    """The cloud (tec-synth options; `sample` > 0: a mesh's faces sampled at that spacing by
    tec-convert), its Laplacian and eigenpairs, the disk targets, and `starts` start points
    spread through the cloud's order. Returns (stem, starts)."""
    import h5py
    stem = os.path.join(work, name.split(" (")[0].replace(" ", "_").replace(",", ""))
    sh([f"{tools}/tec-synth", "-o", stem + ".ply", "-q"] + synth)
    if sample > 0:
        sh([f"{tools}/tec-convert", stem + ".ply", "-o", stem + ".ply", "--sample-faces", str(sample), "-q"])
    sh([f"{tools}/tec-laplace", stem + ".ply", "-o", stem + ".l.h5", "--eigs", str(eigs), "--tool-radius", str(radius), "-q"])
    # Graph distances, as the studies' targets were fixed (before the heat method was the default).
    sh([f"{tools}/tec-target", stem + ".l.h5", "-o", stem + ".t.h5", "-q", "--distance", "graph"] + [f"--disk={d}" for d in disks])
    with h5py.File(stem + ".t.h5", "r") as f:
        p = f["/points"][...]
    return stem, [p[int(k * len(p) / starts + len(p) / (2 * starts))] for k in range(starts)]


def cover(tools, stem, start, radius, steps, extra, tag):
    """One tec-cover run and tec-eval's figures of it: (output, summary, eval run)."""
    out = f"{stem}.{tag}.h5"
    s = json.loads(sh([f"{tools}/tec-cover", stem + ".t.h5", "--start", ",".join(f"{x:.9g}" for x in start), "--radius", str(radius),
                       "--steps", str(steps), "-o", out, "--json", "-q"] + extra))
    e = json.loads(sh([f"{tools}/tec-eval", out, "--goal", "0.6", "--json", "-q"]))["runs"][0]
    return out, s, e


def reached_summary(rs):
    """Share reaching ε_p ≤ 0.6, mean final ε_p and median time to 0.6 of runs {eps, t06}."""
    reached = [r for r in rs if r["eps"] <= 0.6]
    t = [r["t06"] for r in reached if r["t06"] is not None and r["t06"] >= 0]
    return (f"{len(reached)}/{len(rs)} | {statistics.mean(r['eps'] for r in rs):.3f} | "
            f"{statistics.median(t) if t else float('nan'):.0f}")


def slug(variant, k):
    return f"{variant.replace(' ', '_').replace('-', '')}{k}"
