#!/usr/bin/python3
"""tec-cover --preset notebook against the authors' published loop, start by start.

For each object (the authors' cup and plate) and each of its ten published starts: the peer's
pipeline (../shared/peer/authors_pipeline.py: Open3D voxels, robust_laplacian, scipy eigsh,
their numpy loop) and tec's loop (tec-cover --preset notebook --voxel 0.003) on the same
operator — Open3D's voxels in Open3D's order, tec-laplace --compat robust_laplacian -k 40 (the
reference operator depends on the points' order: 5 % in M on the cup between Open3D's order
and tec's), tec-target --red-full — both judged by the neutral judge of bench/fidelity.py at
step STEPS on that cloud and target. --own: tec's own preprocessing instead. Prints one line per start and the
largest difference per object; exit 1 when a difference exceeds --tolerance.

Usage: notebook_agreement.py BUILD_TOOLS_DIR [--data ../shared/data] [--peer ../shared/peer]
       [--steps 500] [--tolerance 0.02] [--work DIR] [--own] [--moved 1e-6]
--moved DX: the peer against itself, its start moved by DX m (the table's row "the peer
against itself").
Needs Debian's python3-open3d, python3-scipy, python3-h5py; skips (exit 77, which ctest shows as skipped)
without them or without the peer."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def write_open3d_voxels(ply, out):
    """The authors' voxel filter (Open3D, colours averaged), in Open3D's point order, as PLY
    with colours as bytes (255 only where the averaged red is exactly 1, as the authors' rule)."""
    import open3d as o3d
    pcd = o3d.io.read_point_cloud(ply).voxel_down_sample(0.003)
    x = np.asarray(pcd.points)
    c = np.floor(np.asarray(pcd.colors) * 255 + 1e-6).clip(0, 255).astype(np.uint8)
    rows = np.zeros(len(x), dtype=[("x", "<f8"), ("y", "<f8"), ("z", "<f8"), ("r", "u1"), ("g", "u1"), ("b", "u1")])
    rows["x"], rows["y"], rows["z"] = x[:, 0], x[:, 1], x[:, 2]
    rows["r"], rows["g"], rows["b"] = c[:, 0], c[:, 1], c[:, 2]
    with open(out, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
                 "property double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n" % len(x)).encode())
        f.write(rows.tobytes())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tools")
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    ap.add_argument("--peer", default=os.path.join(HERE, "..", "..", "shared", "peer"))
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--tolerance", type=float, default=0.02)
    ap.add_argument("--work")
    ap.add_argument("--starts", default="0,1,2,3,4,5,6,7,8,9")
    ap.add_argument("--objects", default="cup,plate")
    ap.add_argument("--own", action="store_true",
                    help="tec's own preprocessing (tec-laplace --voxel 0.003 -k 40) instead of the peer's voxels and operator")
    ap.add_argument("--cover", default="", help="extra tec-cover options")
    ap.add_argument("--moved", type=float, default=0,
                    help="the peer against itself instead: its start moved by this many metres along x (docs: 1e-6)")
    a = ap.parse_args()
    try:
        import h5py  # noqa: F401
        import open3d  # noqa: F401
        from fidelity import judge_positions
    except ImportError as e:
        print(f"skipped: {e}")
        return 77  # ctest's SKIP_RETURN_CODE: shown as skipped, not passed
    script = os.path.join(a.peer, "authors_pipeline.py")
    if not os.path.exists(script) or not os.path.exists(os.path.join(a.data, "cup_X.ply")):
        print("skipped: no peer or no data")
        return 77
    work = a.work or tempfile.mkdtemp(prefix="tec-notebook-")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=a.peer)
    tool = lambda name: os.path.join(a.tools, name)
    worst_all = 0.0
    for obj, cloud, voxels in (("cup", "cup_X", 2.5), ("plate", "plate_shapes", 5.0)):
        if obj not in a.objects.split(","):
            continue
        ply = os.path.join(a.data, cloud + ".ply")
        starts = os.path.join(a.data, cloud + ".starts.csv")
        prep = os.path.join(work, obj + (".own" if a.own else ".peer-operator") + ".h5")  # never a stale file of the other mode
        if not os.path.exists(prep):
            if a.own:  # tec's own preprocessing, as a user runs it
                subprocess.run([tool("tec-laplace"), ply, "--voxel", "0.003", "-k", "40", "--eigs", "200", "-o", prep + ".l.h5", "-q"],
                               check=True)
            else:  # the peer's voxels in the peer's order: the reference operator depends on the order
                voxels_ply = os.path.join(work, obj + ".open3d.ply")
                write_open3d_voxels(ply, voxels_ply)
                subprocess.run([tool("tec-laplace"), voxels_ply, "--compat", "robust_laplacian", "-k", "40", "--eigs", "200",
                                "-o", prep + ".l.h5", "-q"], check=True)
            subprocess.run([tool("tec-target"), prep + ".l.h5", "--red-full", "-o", prep, "-q"], check=True)
        import h5py
        with h5py.File(prep, "r") as f:
            points, p = f["/points"][...], f["/target/p"][...]
        radius = voxels * 0.003
        worst = 0.0
        for s in [int(v) for v in a.starts.split(",")]:
            npz = os.path.join(work, f"{obj}-peer-{s}-{a.steps}.npz")  # keyed by the steps: a shorter run is not this one
            if not os.path.exists(npz):
                subprocess.run([sys.executable, script, ply, starts, "--steps", str(a.steps), "--start", str(s),
                                "--radius-voxels", str(voxels), "--out", npz], check=True, env=env, stdout=subprocess.DEVNULL)
            peer = judge_positions(points, p, np.load(npz)["traj"][: a.steps], radius)
            if a.moved:  # the same pipeline from a start moved by a.moved: how chaotic the loop is
                rows = open(starts).read().splitlines()
                cols = rows[s + 1].split(",")
                cols[0] = repr(float(cols[0]) + a.moved)
                moved_csv = os.path.join(work, f"{obj}-moved-{s}.csv")
                with open(moved_csv, "w") as f:
                    f.write("\n".join(rows[: s + 1] + [",".join(cols)] + rows[s + 2 :]) + "\n")
                moved_npz = os.path.join(work, f"{obj}-peer-moved-{s}-{a.steps}-{a.moved!r}.npz")
                if not os.path.exists(moved_npz):
                    subprocess.run([sys.executable, script, ply, moved_csv, "--steps", str(a.steps), "--start", str(s),
                                    "--radius-voxels", str(voxels), "--out", moved_npz], check=True, env=env, stdout=subprocess.DEVNULL)
                ours = judge_positions(points, p, np.load(moved_npz)["traj"][: a.steps], radius)
                worst = max(worst, abs(ours - peer))
                print(json.dumps({"object": obj, "start": s, "peer": round(peer, 4), "peer_moved": round(ours, 4),
                                  "difference": round(ours - peer, 4)}))
                continue
            out = os.path.join(work, f"{obj}-tec-{s}.h5")
            subprocess.run([tool("tec-cover"), prep, "--preset", "notebook", "--voxel", "0.003", "--radius", str(radius),
                            "--starts", starts, "--start-index", str(s), "--steps", str(a.steps), "--lean", "-q", "-o", out]
                           + a.cover.split(), check=True)
            with h5py.File(out, "r") as f:
                ours = judge_positions(points, p, f["/cover/x"][: a.steps].reshape(-1, 3), radius)
            worst = max(worst, abs(ours - peer))
            print(json.dumps({"object": obj, "start": s, "peer": round(peer, 4), "tec": round(ours, 4), "difference": round(ours - peer, 4)}))
        print(json.dumps({"object": obj, "largest_difference": round(worst, 4)}))
        worst_all = max(worst_all, worst)
    return 1 if worst_all > a.tolerance else 0


if __name__ == "__main__":
    sys.exit(main())
