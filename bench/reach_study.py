#!/usr/bin/python3
"""Reachability (tec-track reach): points per second on one core, and agreement with an
independent brute force (tec-track reach --brute-force 64: every point from 64 other random
configurations, no neighbour's solution), on the authors' cup and plate, for each shipped arm.

Poses (the captures are in the Panda's base frame): as captured (0,0,0); moved 25 cm away
(0.25,0,0: the far part out of reach); moved and turned (0.45,0.1,0 and 1 rad about z).
Agreement is counted away from the border of the brute force's reachable set: on the points
with no point of the other verdict within 1 cm.

  bench/reach_study.py --bin build/tools [--data ../shared/data] [--repeats 3] [--quick]
Exit 1 when the agreement away from the border is below 99 %.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

try:
    import numpy as np
    from scipy.spatial import cKDTree
except ImportError as e:
    print(f"reach_study: skipped: {e}")
    sys.exit(77)

POSES = [("as captured", "0,0,0"), ("25 cm away", "0.25,0,0"), ("away, turned", "0.45,0.1,0,0,0,1")]


def read_ply(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    head = data[:end].decode()
    props = [(l.split()[1], l.split()[-1]) for l in head.splitlines() if l.startswith("property")]
    kinds = {"float": "<f4", "float32": "<f4", "double": "<f8", "float64": "<f8", "uchar": "u1", "uint8": "u1"}
    dt = np.dtype([(name, kinds[t]) for t, name in props])
    n = int(re.search(r"element vertex (\d+)", head).group(1))
    return np.frombuffer(data[end:end + n * dt.itemsize], dtype=dt, count=n)


def reach(tools, cloud, arm, pose, out, extra=()):
    s = subprocess.run([f"{tools}/tec-track", "reach", cloud, "--arm", arm, "--object-pose", pose, "-o", out, "--threads", "1",
                        "--json", "-q", *extra], check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(s)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="the cup, one pose, both arms, one repeat, brute force 16")
    a = ap.parse_args()
    tools = os.path.abspath(a.bin)
    clouds = [("cup", "cup_X.ply"), ("plate", "plate_shapes.ply")]
    if not all(os.path.exists(os.path.join(a.data, f)) for _, f in clouds):
        print(f"reach_study: skipped: no {a.data}/cup_X.ply and plate_shapes.ply")
        return 77
    poses, repeats, brute = POSES, a.repeats, "64"
    if a.quick:
        clouds, poses, repeats, brute = clouds[:1], POSES[1:2], 1, "16"
    work = tempfile.mkdtemp(prefix="tec-reach-study-")
    print("| cloud | arm | pose | points | reachable | points/s, one core (median [min, max]) | brute force: reachable | "
          "agreement away from the border |")
    print("|---|---|---|---|---|---|---|---|")
    worst = 1.0
    for name, f in clouds:
        cloud = os.path.join(a.data, f)
        for arm in ("panda", "ur5e"):
            for label, pose in poses:
                runs = [reach(tools, cloud, arm, pose, os.path.join(work, "a.ply")) for _ in range(repeats)]
                b = reach(tools, cloud, arm, pose, os.path.join(work, "b.ply"), ("--brute-force", brute))
                ra, rb = read_ply(os.path.join(work, "a.ply")), read_ply(os.path.join(work, "b.ply"))
                P = np.stack([ra["x"], ra["y"], ra["z"]], 1).astype(float)
                sa, sb = ra["scalar_reachable"] > 0, rb["scalar_reachable"] > 0
                border = np.array([(sb[idx] != sb[i]).any() for i, idx in enumerate(cKDTree(P).query_ball_point(P, 0.01))])
                inner = ~border
                agree = float((sa[inner] == sb[inner]).mean()) if inner.any() else 1.0
                worst = min(worst, agree)
                pps = [r["points_per_second"] for r in runs]
                print(f"| {name} | {arm} | {label} | {len(P)} | {100 * sa.mean():.1f} % | {statistics.median(pps):,.0f} "
                      f"[{min(pps):,.0f}, {max(pps):,.0f}] | {100 * sb.mean():.1f} % | {100 * agree:.2f} % of {inner.sum()} |", flush=True)
    if worst < 0.99:
        print(f"reach_study: agreement away from the border {100 * worst:.2f} % < 99 %", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
