#!/usr/bin/python3
"""Fits share/tec/slurm/resources.tsv from a sweep's JSON summaries (every tec tool writes its
peak_memory_bytes and timings.total_s): per tool, peak memory and time as
  base + per_mpoint * n_P/1e6 + per_mpoint_mode * n_P/1e6 * modes
by least squares over the runs found, printed as the table submit.sh reads.

  share/tec/slurm/fit-resources.py OUT [OUT ...] > share/tec/slurm/resources.tsv
"""
import glob
import json
import os
import sys

import numpy as np


def runs(folders):
    for folder in folders:
        for p in glob.glob(os.path.join(folder, "**", "*.json"), recursive=True):
            try:
                j = json.load(open(p))
            except (OSError, ValueError):
                continue
            if not isinstance(j, dict) or "peak_memory_bytes" not in j or "tool" not in j:
                continue
            n = j.get("points") or j.get("parameters", {}).get("points")
            if not isinstance(n, (int, float)) or n <= 0:
                continue
            modes = j.get("k") or j.get("modes") or 0
            yield j["tool"], float(n), float(modes if isinstance(modes, (int, float)) else 0), \
                j["peak_memory_bytes"] / 1e6, j["timings"]["total_s"]


def fit(xs, ys):
    """Non-negative least squares by dropping negative terms (three at most)."""
    cols = list(range(xs.shape[1]))
    while True:
        c, *_ = np.linalg.lstsq(xs[:, cols], ys, rcond=None)
        if (c >= 0).all() or len(cols) == 1:
            out = np.zeros(xs.shape[1])
            out[cols] = np.maximum(c, 0)
            return out
        cols.pop(int(np.argmin(c)))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__.strip())
    by = {}
    for tool, n, k, mem, t in runs(sys.argv[1:]):
        by.setdefault(tool, []).append((n, k, mem, t))
    print("# class\tcpus\tmem_base_mb\tmem_per_mpoint_mb\tmem_per_mpoint_mode_mb\ttime_base_s\ttime_per_mpoint_s\ttime_per_mpoint_mode_s\truns\tlargest_points")
    for tool in sorted(by):
        r = np.array(by[tool])
        x = np.column_stack([np.ones(len(r)), r[:, 0] / 1e6, r[:, 0] / 1e6 * r[:, 1]])
        m, t = fit(x, r[:, 2]), fit(x, r[:, 3])
        print(f"{tool.removeprefix('tec-')}\t1\t{m[0]:.0f}\t{m[1]:.0f}\t{m[2]:.2f}\t{t[0]:.1f}\t{t[1]:.1f}\t{t[2]:.3f}\t{len(r)}\t{int(r[:, 0].max())}")


if __name__ == "__main__":
    main()
