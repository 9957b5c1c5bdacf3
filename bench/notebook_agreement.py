#!/usr/bin/python3
"""tec-cover --preset notebook against the authors' published loop, start by start.

For each object (the authors' cup and plate) and each of its ten published starts: the peer's
pipeline (../shared/peer/authors_pipeline.py: Open3D voxels, robust_laplacian, scipy eigsh,
their numpy loop) and tec's (tec-laplace --voxel 0.003 -k 40 --eigs 200, tec-target
--red-full, tec-cover --preset notebook --voxel 0.003), both judged by the neutral judge of
bench/fidelity.py at step STEPS on tec's cloud and target. Prints one line per start and the
largest difference per object; exit 1 when a difference exceeds --tolerance.

Usage: notebook_agreement.py BUILD_TOOLS_DIR [--data ../shared/data] [--peer ../shared/peer]
       [--steps 500] [--tolerance 0.02] [--work DIR]
Needs Debian's python3-open3d, python3-scipy, python3-h5py; skips (exit 0) without them or
without the peer."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tools")
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    ap.add_argument("--peer", default=os.path.join(HERE, "..", "..", "shared", "peer"))
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--tolerance", type=float, default=0.02)
    ap.add_argument("--work")
    ap.add_argument("--starts", default="0,1,2,3,4,5,6,7,8,9")
    a = ap.parse_args()
    try:
        import h5py  # noqa: F401
        import open3d  # noqa: F401
        from fidelity import judge_positions
    except ImportError as e:
        print(f"skipped: {e}")
        return 0
    script = os.path.join(a.peer, "authors_pipeline.py")
    if not os.path.exists(script) or not os.path.exists(os.path.join(a.data, "cup_X.ply")):
        print("skipped: no peer or no data")
        return 0
    work = a.work or tempfile.mkdtemp(prefix="tec-notebook-")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=a.peer)
    tool = lambda name: os.path.join(a.tools, name)
    worst_all = 0.0
    for obj, cloud, voxels in (("cup", "cup_X", 2.5), ("plate", "plate_shapes", 5.0)):
        ply = os.path.join(a.data, cloud + ".ply")
        starts = os.path.join(a.data, cloud + ".starts.csv")
        prep = os.path.join(work, obj + ".h5")
        if not os.path.exists(prep):
            subprocess.run([tool("tec-laplace"), ply, "--voxel", "0.003", "-k", "40", "--eigs", "200", "-o", prep + ".l.h5", "-q"], check=True)
            subprocess.run([tool("tec-target"), prep + ".l.h5", "--red-full", "-o", prep, "-q"], check=True)
        import h5py
        with h5py.File(prep, "r") as f:
            points, p = f["/points"][...], f["/target/p"][...]
        radius = voxels * 0.003
        worst = 0.0
        for s in [int(v) for v in a.starts.split(",")]:
            npz = os.path.join(work, f"{obj}-peer-{s}.npz")
            if not os.path.exists(npz):
                subprocess.run([sys.executable, script, ply, starts, "--steps", str(a.steps), "--start", str(s),
                                "--radius-voxels", str(voxels), "--out", npz], check=True, env=env, stdout=subprocess.DEVNULL)
            peer = judge_positions(points, p, np.load(npz)["traj"][: a.steps], radius)
            out = os.path.join(work, f"{obj}-tec-{s}.h5")
            subprocess.run([tool("tec-cover"), prep, "--preset", "notebook", "--voxel", "0.003", "--radius", str(radius),
                            "--starts", starts, "--start-index", str(s), "--steps", str(a.steps), "--lean", "-q", "-o", out], check=True)
            with h5py.File(out, "r") as f:
                ours = judge_positions(points, p, f["/cover/x"][: a.steps].reshape(-1, 3), radius)
            worst = max(worst, abs(ours - peer))
            print(json.dumps({"object": obj, "start": s, "peer": round(peer, 4), "tec": round(ours, 4), "difference": round(ours - peer, 4)}))
        print(json.dumps({"object": obj, "largest_difference": round(worst, 4)}))
        worst_all = max(worst_all, worst)
    return 1 if worst_all > a.tolerance else 0


if __name__ == "__main__":
    sys.exit(main())
