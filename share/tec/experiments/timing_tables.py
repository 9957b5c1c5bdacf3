#!/usr/bin/python3
"""The timing tables of docs/reproduction.md (Figs. 4-5) from a sweep's outputs, as Markdown.

  share/tec/experiments/timing_tables.py OUT      (OUT of `make ... GRID=full`)
"""
import csv
import glob
import json
import os
import sys


def num(v):
    return f"{float(v):.4g}"


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def laplacian_seconds(out, kind):
    """n_P -> seconds of the Laplacian (tec-laplace's own timing) per cloud of the timing study."""
    t = {}
    for p in glob.glob(os.path.join(out, "timing", kind, "*.json")):
        j = json.load(open(p))  # the Laplacian's summaries (n1000.json, v0.003.json) among the runs'

        if j.get("tool") == "tec-laplace":
            t[int(j["points"])] = j["timings"]["laplacian_s"]
    return t


def preprocessing(out, kind):
    lap = laplacian_seconds(out, kind)
    eig, fac = {}, {}
    for r in rows(os.path.join(out, "figures", f"fig4-{kind}.csv")):
        n = int(r["points"])
        if r["k"]:
            eig[(n, int(r["k"]))] = float(r["timings.eigs_s"])
        elif r["timings.factorize_s"]:
            fac[n] = float(r["timings.factorize_s"])
    ks = sorted({k for _, k in eig})
    print("| n_P | Laplacian | factorization (implicit) | " + " | ".join(f"eigenbasis n_M={k}" for k in ks) +
          " | eigenbasis / factorization (n_M=100) |")
    print("|---" * (len(ks) + 4) + "|")
    for n in sorted(fac):
        cells = [str(n), num(lap[n]) if n in lap else "-", num(fac[n])] + [num(eig[(n, k)]) for k in ks]
        cells.append(f"{eig[(n, 100)] / fac[n]:.0f}×" if (n, 100) in eig else "-")
        print("| " + " | ".join(cells) + " |")


def steps(out, kind):
    paper, inc, implicit = {}, {}, {}
    for r in rows(os.path.join(out, "figures", f"fig5-{kind}.csv")):
        n = int(r["points"])
        if r["parameters.heat"] == "implicit":
            implicit[n] = float(r["us_per_step_loop"])
        elif r["parameters.naive"] == "true":
            paper[(n, int(r["modes"]))] = float(r["us_per_step_loop"])
    for r in rows(os.path.join(out, "figures", f"fig5-incremental-{kind}.csv")):
        if r["parameters.heat"] == "spectral":
            inc[(int(r["points"]), int(r["modes"]))] = float(r["us_per_step_loop"])
    ks = sorted({k for _, k in inc})
    print("| n_P | implicit | " + " | ".join(f"spectral, paper n_M={k}" for k in ks) + " | " +
          " | ".join(f"incremental n_M={k}" for k in ks) + " |")
    print("|---" * (2 * len(ks) + 2) + "|")
    for n in sorted(implicit):
        cells = [str(n), num(implicit[n])] + [num(paper[(n, k)]) if (n, k) in paper else "-" for k in ks]
        cells += [num(inc[(n, k)]) if (n, k) in inc else "-" for k in ks]
        print("| " + " | ".join(cells) + " |")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip())
    out = sys.argv[1]
    for title, fn, kind in [("Preprocessing (s), the sphere.", preprocessing, "sphere"),
                            ("One more step (µs), the sphere.", steps, "sphere"),
                            ("Preprocessing (s), the plate voxel-filtered (5, 3, 2, 1.5 mm).", preprocessing, "plate"),
                            ("One more step (µs), the plate.", steps, "plate")]:
        print(f"**{title}**\n")
        fn(out, kind)
        print()


if __name__ == "__main__":
    main()
