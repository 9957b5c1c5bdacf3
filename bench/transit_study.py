#!/usr/bin/python3
"""Transits on captures in pieces: tec-cover's default against --transit off and SMC.

The surfaces were fixed before any run (issue 34's held-out discipline). Development (the
transit rule's constants, --transit-depletion and --clearance, were chosen on these):
  plate cut 12 cm   a 0.4 m square cut in two pieces 12 cm apart, a 10 cm tool (r_a 5 cm),
                    a disk target on each piece (the issue's example)
  plate, dropouts   a 0.3 m square with two dropout bands 4 cm wide, a 3 cm tool, three disks
Held out (reported, not tuned on):
  cylinder cut      an open cylinder (r 5 cm, h 15 cm) cut by a 3 cm slab into two half
                    shells, a 2 cm tool, a disk on each
  bowl, dropouts    a hemisphere (r 8 cm) with three dropout bands 2 cm wide, a 1.6 cm tool,
                    two disks
  large plate cut   a 1 m square cut by 5 cm, a 2 cm tool (some 2,500 footprints), four disks
  sphere (control)  one piece: transits must change nothing
Shortcuts within a part (a flight toward a journey's goal when the way through the air is clear
and takes at most --transit-shortcut of the time along the surface), fixed before any run:
Development (--transit-shortcut 0.5 was chosen on it):
  channel deep      an open U profile 30 cm long, floor 8 cm, walls 20 cm, a 3 cm tool, a disk
                    near the top of each wall (20 cm down, 8 cm across and 20 cm up along it)
Held out:
  channel narrow    floor 3 cm, walls 12 cm, 15 cm long, a 1.6 cm tool, disks high on both walls
                    and one on the floor
  channel wide      floor 20 cm, walls 6 cm (the way through the air saves too little: no shortcut
                    should be taken), disks on both walls and the floor
  tube (control)    an open cylinder (r 5 cm, h 15 cm), disks on opposite sides: the straight way
                    runs through the wall, so no flight may take it
  bowl (control)    a hemisphere (r 8 cm), disks at opposite rims: the air saves < 10 %
Five starts each (points spread through the cloud's order), 2,000 steps (the large plate
5,000); per variant: the share of starts that reach ε_p ≤ 0.6, the final ε_p (mean), the
time to 0.6 (median over those that reach it), transits per run, the share of steps in
transit, the largest share of steps an edge held the agent, and the share of runs that
touched every reachable part holding target.

  bench/transit_study.py --bin build/tools [--quick] [--depletion D,...] [--work DIR]
Exit 1 when, on a development surface, the default reaches ε_p ≤ 0.6 from fewer starts
than --transit off or than --transit-shortcut 0.
"""
import argparse
import os
import statistics
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"transit_study: skipped: {e}")
    sys.exit(77)
from coverage_study import cover, prepare, reached_summary, slug

# name, set, tec-synth options, tool radius, disks (x,y,z,r), steps
SURFACES = [
    ("plate cut 12 cm", "dev", ["--shape", "square", "--size", "0.4", "-n", "8000", "--cut", "0.12"], 0.05,
     ["-0.13,0,0,0.04", "0.13,0,0,0.04"], 2000),
    ("plate, dropouts", "dev", ["--shape", "square", "--size", "0.3", "-n", "10000", "--dropouts", "2", "--dropout-width", "0.04",
                                "--seed", "3"], 0.015, ["-0.1,-0.1,0,0.03", "0.1,0,0,0.03", "0,0.1,0,0.03"], 2000),
    ("cylinder cut", "held out", ["--shape", "cylinder", "--radius", "0.05", "--height", "0.15", "-n", "10000", "--cut", "0.03"],
     0.01, ["0,0.05,0.05,0.025", "0,-0.05,0.1,0.025"], 2000),
    ("bowl, dropouts", "held out", ["--shape", "hemisphere", "--radius", "0.08", "-n", "10000", "--dropouts", "3",
                                    "--dropout-width", "0.02", "--seed", "5"], 0.008, ["0.05,0,-0.06,0.025", "-0.04,0.04,-0.05,0.025"], 2000),
    ("large plate cut", "held out", ["--shape", "square", "--size", "1", "-n", "60000", "--cut", "0.05"], 0.01,
     ["-0.3,-0.2,0,0.06", "-0.2,0.3,0,0.06", "0.3,0.25,0,0.06", "0.25,-0.3,0,0.06"], 5000),
    ("sphere (control)", "held out", ["--shape", "sphere", "--radius", "0.05", "-n", "6000"], 0.005,
     ["0,0,0.05,0.02", "0.05,0,0,0.015"], 2000),
    ("channel deep", "dev", ["--shape", "channel", "--size", "0.3", "--width", "0.08", "--height", "0.2", "-n", "10000"], 0.015,
     ["-0.04,-0.08,0.17,0.03", "0.04,0.08,0.17,0.03"], 2000),
    ("channel narrow", "held out", ["--shape", "channel", "--size", "0.15", "--width", "0.03", "--height", "0.12", "-n", "12000"],
     0.008, ["-0.015,-0.04,0.1,0.015", "0.015,0.04,0.1,0.015", "0,0,0,0.012"], 2000),
    ("channel wide", "held out", ["--shape", "channel", "--size", "0.3", "--width", "0.2", "--height", "0.06", "-n", "12000"],
     0.015, ["-0.1,0,0.04,0.025", "0.1,0.05,0.04,0.025", "0,-0.1,0,0.025"], 2000),
    ("tube (control)", "held out", ["--shape", "cylinder", "--radius", "0.05", "--height", "0.15", "-n", "10000"], 0.01,
     ["0.05,0,0.075,0.02", "-0.05,0,0.075,0.02"], 2000),
    ("bowl (control)", "held out", ["--shape", "hemisphere", "--radius", "0.08", "-n", "10000"], 0.01,
     ["0.07,0,-0.035,0.02", "-0.07,0,-0.035,0.02"], 2000),
]
VARIANTS = [("default", []), ("no shortcut", ["--transit-shortcut", "0"]), ("--transit off", ["--transit", "off"]),
            ("SMC", ["--controller", "smc"])]


def run(tools, stem, start, radius, steps, extra, tag):
    _, s, e = cover(tools, stem, start, radius, steps, extra, tag)
    parts = [q for q in s["parts"]["list"] if q["reachable"] and q["target_mass"] > 0]
    return {"eps": e["epsilon_p_final"], "t06": e.get("time_to_goal_s"), "transits": s["transits"]["count"] + s["transits"]["glides"],
            "shortcuts": s["transits"]["shortcuts"],
            "transit_share": s["transits"]["share"], "edge": s["edge_stop_share"],
            "every_part": all(q["target_left"] < q["target_mass"] for q in parts)}


def row(name, kind, variant, rs):
    return (f"| {name} | {kind} | {variant} | {reached_summary(rs)} | {statistics.mean(r['transits'] for r in rs):.1f} | "
            f"{statistics.mean(r['shortcuts'] for r in rs):.1f} | "
            f"{100 * statistics.mean(r['transit_share'] for r in rs):.1f} % | {100 * max(r['edge'] for r in rs):.1f} % | "
            f"{sum(r['every_part'] for r in rs)}/{len(rs)} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--work")
    ap.add_argument("--quick", action="store_true", help="the first development surface, two starts, default and off")
    ap.add_argument("--depletion", help="development sweep of --transit-depletion: D,D,... (default variant only)")
    a = ap.parse_args()
    tools = os.path.abspath(a.bin)
    work = a.work or tempfile.mkdtemp(prefix="tec-transit-study-")
    os.makedirs(work, exist_ok=True)
    surfaces = SURFACES[:1] if a.quick else SURFACES
    variants = [VARIANTS[0], VARIANTS[2]] if a.quick else VARIANTS
    if a.depletion:
        surfaces = [s for s in SURFACES if s[1] == "dev"]
        variants = [(f"depletion {d}", ["--transit-depletion", d]) for d in a.depletion.split(",")]
    print("| surface | set | variant | ε_p ≤ 0.6 | final ε_p | time to 0.6 (s) | transits | of them shortcuts | in transit | edge held (max) | "
          "every part |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    failed = []
    for name, kind, synth, radius, disks, steps in surfaces:
        stem, starts = prepare(tools, work, name, synth, radius, disks)
        if a.quick:
            starts = starts[:2]
        reached = {}
        for variant, extra in variants:
            rs = [run(tools, stem, s, radius, steps, extra, slug(variant, k)) for k, s in enumerate(starts)]
            reached[variant] = sum(r["eps"] <= 0.6 for r in rs)
            print(row(name, kind, variant, rs), flush=True)
        if kind == "dev" and "default" in reached and reached["default"] < max(reached.get("--transit off", 0), reached.get("no shortcut", 0)):
            failed.append(name)
    if failed:
        print("transit_study: the default reached 0.6 from fewer starts than --transit off on " + ", ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
