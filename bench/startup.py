#!/usr/bin/python3
"""Start-up and the default thread count: what a tool costs beyond its work, and whether the
default thread count is the right one, new build against a baseline build, alternating.

What it measures (each repeat runs the builds in turn, the order rotated per repeat):

  start      `tec-info --version`: the wall time of the whole process (loading, static
             constructors, the thread choice, exit), the median of 10 runs.
  overhead   `tec-laplace CLOUD -o l.h5 --json` on a small capture (the cup when the shared
             data is there, else a 1,500-point tec-synth cloud): the process's wall time less
             the work its summary reports (timings.total_s); the issue's bound is 5 ms.
  pipeline   a five-tool pipeline on the same cloud (tec-laplace, tec-eigs -k 50, tec-target,
             tec-cover 200 steps, tec-info): the sum of the processes' wall times against the
             sum of their reported work.
  threads    (--threads-check) tec-laplace on a 100,000-point sphere with the default thread
             count against --threads 2 on the quiet machine, run right after another tool (a
             tec-synth of the same cloud: the minute's load average then counts it), and,
             with one busy-loop process on one core, against --threads 1. The default's ratio
             should be >= 0.95 of --threads 2 quiet and >= 0.9 of --threads 1 under load.

Ratios are base/new (> 1: the new build is faster) per repeat, then median (min-max).
A ratio whose range straddles 1 is no evidence of a difference.

Example: bench/startup.py --new build/tools --base /tmp/base/build/tools --repeats 5 --threads-check
The smoke test (bench.startup_smoke) runs one repeat of the new build alone on a small cloud.
"""
import argparse
import json
import multiprocessing
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time


def run(cmd, **kw):
    t = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"startup.py: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    return wall, r.stdout


def work_of(stdout):
    return json.loads(stdout)["timings"]["total_s"]


def start_time(bin_dir):
    walls = [run([f"{bin_dir}/tec-info", "--version"])[0] for _ in range(10)]
    return statistics.median(walls)


def overhead(bin_dir, cloud, tmp):
    wall, out = run([f"{bin_dir}/tec-laplace", cloud, "-o", f"{tmp}/l.h5", "--json", "-q"])
    return wall - work_of(out), wall


def pipeline(bin_dir, cloud, tmp):
    # A target and a start at the middle of the cloud's box (its points lie in any frame).
    box = json.loads(run([f"{bin_dir}/tec-info", cloud, "--json", "-q"])[1])["bbox"]
    mid = [(a + b) / 2 for a, b in zip(box["min"], box["max"])]
    size = max(b - a for a, b in zip(box["min"], box["max"]))
    at = ",".join(f"{v:.6g}" for v in mid)
    steps = [
        ["tec-laplace", cloud, "-o", f"{tmp}/p1.h5"],
        ["tec-eigs", f"{tmp}/p1.h5", "-k", "50", "-o", f"{tmp}/p2.h5"],
        ["tec-target", f"{tmp}/p2.h5", "--gaussian", f"{at},{size / 8:.6g}", "-o", f"{tmp}/p3.h5"],
        ["tec-cover", f"{tmp}/p3.h5", "--start", at, "--steps", "200", "-o", f"{tmp}/p4.h5"],
        ["tec-info", f"{tmp}/p4.h5"],
    ]
    wall_sum = work_sum = 0.0
    for s in steps:
        wall, out = run([f"{bin_dir}/{s[0]}"] + s[1:] + ["--json", "-q"])
        wall_sum += wall
        work_sum += work_of(out)
    return wall_sum, work_sum


def laplace_100k(bin_dir, cloud, tmp, threads):
    # Right after another tool, as in a pipeline or a make sweep.
    run([f"{bin_dir}/tec-info", cloud])
    args = [f"{bin_dir}/tec-laplace", cloud, "-o", f"{tmp}/big.h5", "--json", "-q"]
    if threads:
        args += ["--threads", str(threads)]
    wall, out = run(args)
    s = json.loads(out)
    return wall, s["threads"], s["threads_from"]


def alternate(bin_dir, cloud, tmp, threads, repeats):
    """The default thread count and --threads THREADS in turn (which goes first alternates):
    their wall times and the counts the default chose."""
    default, fixed, chosen = [], [], []
    for k in range(repeats):
        for variant in ((None, threads) if k % 2 == 0 else (threads, None)):
            w, t, src = laplace_100k(bin_dir, cloud, tmp, variant)
            (default if variant is None else fixed).append(w)
            if variant is None:
                chosen.append(f"{t} ({src})")
    return default, fixed, chosen


def hog():
    return subprocess.Popen([sys.executable, "-c", "while True: pass"])


def spread(values):
    if not values:
        return "-"
    return f"{statistics.median(values):.3g} ({min(values):.3g}-{max(values):.3g})"


def ms(values):
    return spread([1000 * v for v in values]) + " ms"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--new", required=True, help="folder of the tools to measure")
    ap.add_argument("--base", help="folder of a baseline build's tools (optional)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "../../shared/data"))
    ap.add_argument("--threads-check", action="store_true")
    ap.add_argument("--smoke", action="store_true", help="one repeat, a 300-point cloud, no threads check")
    a = ap.parse_args()
    builds = [("new", a.new)] + ([("base", a.base)] if a.base else [])
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
    print(f"# {cpu}, {multiprocessing.cpu_count()} CPUs; load average at start {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as tmp:
        cup = os.path.join(a.data, "cup_X.ply")
        if os.path.exists(cup) and not a.smoke:
            cloud = cup
        else:
            cloud = f"{tmp}/small.ply"
            run([f"{a.new}/tec-synth", "-n", "300" if a.smoke else "1500", "-o", cloud, "-q"])
        repeats = 1 if a.smoke else a.repeats
        r = {name: {"start": [], "overhead": [], "wall": [], "pipe_wall": [], "pipe_work": []} for name, _ in builds}
        for k in range(repeats):
            order = builds[k % len(builds):] + builds[:k % len(builds)]
            for name, d in order:
                r[name]["start"].append(start_time(d))
                o, w = overhead(d, cloud, tmp)
                r[name]["overhead"].append(o)
                r[name]["wall"].append(w)
                pw, pk = pipeline(d, cloud, tmp)
                r[name]["pipe_wall"].append(pw)
                r[name]["pipe_work"].append(pk)
        print(f"cloud: {cloud}; repeats: {repeats}")
        print("| build | tec-info --version | tec-laplace process | its overhead over its work | 5-tool pipeline processes | their work |")
        print("|---|---|---|---|---|---|")
        for name, _ in builds:
            x = r[name]
            print(f"| {name} | {ms(x['start'])} | {ms(x['wall'])} | {ms(x['overhead'])} | {ms(x['pipe_wall'])} | {ms(x['pipe_work'])} |")
        if a.base:
            ratio = lambda key: spread([b / n for b, n in zip(r["base"][key], r["new"][key])])
            print(f"base/new: start {ratio('start')}, tec-laplace process {ratio('wall')}, pipeline {ratio('pipe_wall')}")
        for name, _ in builds:
            if not all(o > -0.002 for o in r[name]["overhead"]):
                sys.exit(f"startup.py: {name}: a process shorter than the work it reports: {r[name]['overhead']}")
        if a.threads_check and not a.smoke:
            big = f"{tmp}/sphere100k.ply"
            run([f"{a.new}/tec-synth", "-s", "sphere", "-n", "100000", "-o", big, "-q"])
            rows = []
            for name, d in builds:
                quiet_default, quiet_two, chosen_quiet = alternate(d, big, tmp, 2, repeats)
                h = hog()
                try:
                    time.sleep(1.0)
                    hog_default, hog_one, chosen_hog = alternate(d, big, tmp, 1, repeats)
                finally:
                    h.kill()
                    h.wait()
                rows.append((name, spread([t / q for t, q in zip(quiet_two, quiet_default)]),
                             spread([o / q for o, q in zip(hog_one, hog_default)]), chosen_quiet, chosen_hog))
            print("| build | quiet: --threads 2 / default | threads chosen quiet | one busy core: --threads 1 / default | threads chosen under load |")
            print("|---|---|---|---|---|")
            for name, q, h, cq, ch in rows:
                print(f"| {name} | {q} | {', '.join(cq)} | {h} | {', '.join(ch)} |")
    print(f"# load average at end {os.getloadavg()}")


if __name__ == "__main__":
    main()
