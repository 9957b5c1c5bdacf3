#!/usr/bin/python3
"""Single-vector Lanczos against the block Krylov-Schur solver, alternating, and the floor of each.

For each cloud: one untimed tec-laplace run makes C and M; then, per repeat, tec-eigs with
--block 0 (single-vector thick-restart Lanczos) and --block 8 (block Krylov-Schur), in an order
that alternates between repeats, at tec's default thread count (and, with --threads1, also
--threads 1 for Lanczos: the block solver does not use a second thread).  Reported per cloud:
the medians of each, the ratio Lanczos/block (median (min-max) of the per-repeat ratios: > 1
means the block solver is faster), solves, restarts, largest residuals, and a floor estimate:

  floor = solves x (the block run's measured seconds per solved column)
        + orthogonalization multiply-adds x 2 / (dgemm rate)

where the multiply-adds are those of one Gram-Schmidt pass of every basis vector against the
basis before it and the Ritz-vector rotations (first cycle n m^2, each later step 2 n m, each
restart n m keep, the end n m nev; m = basis_vectors, nev = pairs_computed from the JSON
summary), and the dgemm rate is bench_eigs's BM_BasisPass with 64 columns at the nearest size
(6,000 / 30,000 / 100,000 rows, 550 basis vectors): what the orthogonalization would cost if it
ran as one pass of large blocks at the best rate this machine gives that shape.

Clouds: plate (the shared capture, tec-laplace --voxel 0.003 -k 40), sphereN (tec-synth sphere,
N points, seeded, -k 30), and the held-out ones of side_by_side.py (saddle15k, torus25k,
strip40k) plus torus150k.  Needs the tools (--bin), bench_eigs (--bench-eigs) and, for the
plate, ../shared/data.  Example:
  bench/eigs_block.py --bin build/tools --bench-eigs build/bench/bench_eigs --clouds plate,sphere30k --repeats 3
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

import clouds

SYNTH = {
    "sphere3k": ["-s", "sphere", "-n", "3000", "--seed", "1"],
    "sphere10k": ["-s", "sphere", "-n", "10000", "--seed", "1"],
    "sphere20k": ["-s", "sphere", "-n", "20000", "--seed", "1"],
    "sphere30k": ["-s", "sphere", "-n", "30000", "--seed", "1"],
    "sphere100k": ["-s", "sphere", "-n", "100000", "--seed", "1"],
    # held out (never used to choose the block threshold): side_by_side.py's, and a larger torus
    **clouds.HELD_OUT,
    "torus150k": ["-s", "torus", "-n", "150000", "--sampling", "uneven", "--seed", "24"],
}


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"eigs_block: {' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    return p.stdout


def prepare(cloud, args):
    h5 = os.path.join(args.work, cloud + ".h5")
    if os.path.exists(h5):
        return h5
    tools = args.bin
    if cloud == "plate":
        src = os.path.join(args.data, "plate_shapes.ply")
        if not os.path.exists(src):
            print(f"eigs_block: {src} missing: skipping the plate", file=sys.stderr)
            return None
        run([os.path.join(tools, "tec-laplace"), src, "--voxel", "0.003", "-k", "40", "-o", h5, "-q"])
    else:
        ply = os.path.join(args.work, cloud + ".ply")
        run([os.path.join(tools, "tec-synth")] + SYNTH[cloud] + ["-o", ply, "-q"])
        run([os.path.join(tools, "tec-laplace"), ply, "-k", "30", "-o", h5, "-q"])
    return h5


def eigs(h5, block, threads, args):
    cmd = [os.path.join(args.bin, "tec-eigs"), h5, "-k", str(args.k), "--block", str(block), "-o",
           os.path.join(args.work, "out.h5"), "--json", "-q"]
    if threads:
        cmd += ["--threads", str(threads)]
    return json.loads(run(cmd))


def dgemm_rates(args):
    pattern = "BasisPass/6000/550/64" if args.quick else "BasisPass/[0-9]+/550/64"
    out = run([args.bench_eigs, "--benchmark_filter=" + pattern, "--benchmark_format=json",
               "--benchmark_min_time=" + ("0.01" if args.quick else "0.2")])
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        rows = int(b["name"].split("/")[1])
        rates[rows] = b["GFLOPs"] * 1e9
    return rates


def floor_s(d, per_column, rate):
    n, m, nev = d["points"], d["basis_vectors"], d["pairs_computed"]
    steps, restarts = d["solves"], d["restarts"]
    keep = nev + (m - nev) // 2
    madds = n * m * m + 2 * n * m * max(0, steps - m) + restarts * n * m * keep + n * m * nev
    return steps * per_column + 2 * madds / rate


def fmt_s(x):
    return f"{x:.2f} s" if x >= 1 else f"{x * 1e3:.0f} ms"


def ratio(vals):
    return f"{statistics.median(vals):.2f} ({min(vals):.2f}–{max(vals):.2f})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--bench-eigs", required=True)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data"))
    ap.add_argument("--clouds", default="plate,sphere10k,sphere30k,sphere100k")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--k", type=int, default=200)
    ap.add_argument("--threads1", action="store_true", help="also Lanczos with --threads 1")
    ap.add_argument("--work", default="/tmp/eigs_block")
    ap.add_argument("--quick", action="store_true", help="the dgemm rate at 6,000 rows only, briefly (the smoke test)")
    ap.add_argument("--max-eig-diff", type=float, default=1e-9,
                    help="fail (exit 1) if the two solvers' eigenvalues differ by more, relative")
    ap.add_argument("--json")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    rates = dgemm_rates(args)
    rows, record = [], {"rates": rates, "clouds": {}}
    for cloud in args.clouds.split(","):
        h5 = prepare(cloud, args)
        if not h5:
            continue
        variants = [("lanczos", 0, None), ("block", 8, None)] + ([("lanczos1", 0, 1)] if args.threads1 else [])
        got = {v[0]: [] for v in variants}
        for rep in range(args.repeats):
            order = variants if rep % 2 == 0 else variants[::-1]
            for name, block, threads in order:
                d = eigs(h5, block, threads, args)
                got[name].append(d)
                print(f"[eigs_block] {cloud} {rep} {name}: {d['timings']['eigs_s']:.3f} s", file=sys.stderr, flush=True)
        t = {k: [d["timings"]["eigs_s"] for d in v] for k, v in got.items()}
        a, c = got["lanczos"][0], got["block"][0]
        diff = max(abs(x - y) / max(abs(x), 1e-9 * abs(a["largest_eigenvalue"]))
                   for x, y in zip(a["first_eigenvalues"] + [a["largest_eigenvalue"]],
                                   c["first_eigenvalues"] + [c["largest_eigenvalue"]]))
        if diff > args.max_eig_diff:
            sys.exit(f"eigs_block: {cloud}: the solvers' eigenvalues differ by {diff:.1e} relative "
                     f"(more than --max-eig-diff {args.max_eig_diff:g})")
        b = got["block"][0]
        n = b["points"]
        rate = rates[min(rates, key=lambda r: abs(r - n))]
        per_column = statistics.median(d["stages_s"]["solves"] / d["solves"] for d in got["block"])
        fl = floor_s(b, per_column, rate)
        row = {
            "cloud": cloud, "points": n,
            "lanczos_s": statistics.median(t["lanczos"]), "block_s": statistics.median(t["block"]),
            "ratio": [a / c for a, c in zip(t["lanczos"], t["block"])],
            "threads": got["lanczos"][0]["threads"],
            "solves": (got["lanczos"][0]["solves"], b["solves"]), "restarts": (got["lanczos"][0]["restarts"], b["restarts"]),
            "residual": (got["lanczos"][0]["max_residual"], b["max_residual"]),
            "floor_s": fl, "eig_rel_diff": diff, "per_column_ms": per_column * 1e3, "rate_gflops": rate / 1e9,
        }
        if args.threads1:
            row["lanczos1_s"] = statistics.median(t["lanczos1"])
            row["ratio1"] = [a / c for a, c in zip(t["lanczos1"], t["block"])]
        rows.append(row)
        record["clouds"][cloud] = row
    head = "| cloud | points | Lanczos (default threads) | block 8 | Lanczos/block median (min–max) |"
    sep = "|---|---|---|---|---|"
    if args.threads1:
        head += " Lanczos 1 thread / block |"
        sep += "---|"
    head += " solves L / B | restarts L / B | max residual L / B | block floor | floor / block |"
    sep += "---|---|---|---|---|"
    print(head)
    print(sep)
    for r in rows:
        line = (f"| {r['cloud']} | {r['points']:,} | {fmt_s(r['lanczos_s'])} ({r['threads']} thr) | {fmt_s(r['block_s'])} | "
                f"{ratio(r['ratio'])} |")
        if args.threads1:
            line += f" {ratio(r['ratio1'])} |"
        line += (f" {r['solves'][0]} / {r['solves'][1]} | {r['restarts'][0]} / {r['restarts'][1]} | "
                 f"{r['residual'][0]:.1e} / {r['residual'][1]:.1e} | {fmt_s(r['floor_s'])} "
                 f"({r['per_column_ms']:.2f} ms/column, {r['rate_gflops']:.0f} GFLOP/s) | {r['floor_s'] / r['block_s']:.2f} |")
        print(line)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(record, f, indent=1)


if __name__ == "__main__":
    main()
