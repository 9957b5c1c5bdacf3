#!/usr/bin/python3
"""The neutral judge of the coverage issue, on tec-cover outputs.

Coverage: for each point, the number of steps (up to STEP) the agent lay within r_a of it;
p: the target of the file; eps = ||max(p - c, 0)||_2 / ||p||_2 with p and c each normalized
to sum 1. Usage: fidelity.py STEP RADIUS FILE.h5 [FILE.h5 ...]  -> one line per file, then the mean.
"""
import sys

import h5py
import numpy as np
from scipy.spatial import cKDTree


def judge_positions(pts, p, x, radius):
    """The judge of agent positions x (n, 3) on points pts with target p."""
    tree = cKDTree(pts)
    count = np.zeros(len(pts))
    for row in x:
        for i in tree.query_ball_point(row, radius):
            count[i] += 1
    c = count / count.sum()
    q = p / p.sum()
    return np.linalg.norm(np.maximum(q - c, 0)) / np.linalg.norm(q)


def judge(path, step, radius):
    with h5py.File(path, "r") as f:
        pts = f["/points"][...]
        p = f["/target/p"][...]
        x = f["/cover/x"][:step]  # (T, A, 3): agent positions
    return judge_positions(pts, p, x.reshape(-1, 3), radius)


def main():
    step, radius = int(sys.argv[1]), float(sys.argv[2])
    values = []
    for path in sys.argv[3:]:
        e = judge(path, step, radius)
        values.append(e)
        print(f"{path}\t{e:.4f}")
    print(f"mean\t{np.mean(values):.4f}")


if __name__ == "__main__":
    main()
