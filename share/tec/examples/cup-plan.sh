#!/bin/sh
# From a capture to a motion stack, end to end (README.md, "What the arm can reach"): a cup on the
# table in front of the Panda; what the arm reaches of it (a map, the share of the target); the
# coverage of what it reaches; a joint trajectory along that run exported to ROS 2 MCAP (and a
# ROS 1 bag), read back as a motion stack would hand it over, and followed in simulation.
#
#   sh share/tec/examples/cup-plan.sh [OUT [CUP.ply]]   (tools on PATH, or TEC_BIN=build/tools; OUT: cup-plan-example)
#
# CUP.ply: the authors' cup (../shared/data/cup_X.ply, or $TEC_DATA/cup_X.ply) when there, already
# in the Panda's base frame (object pose 0,0,0, its own start positions); else a cup made here
# (tec-synth: the side a camera saw, with a red cross), put 45 cm in front of the arm with its
# seen side toward it. POSE overrides the object pose (X,Y,Z in m, then roll, pitch, yaw in rad);
# START=X,Y,Z gives the agent's start on a cup without a .starts.csv beside it.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-cup-plan-example}
cup=${2:-}
[ -n "${TEC_BIN:-}" ] && PATH=$(cd "$TEC_BIN" && pwd):$PATH
for d in "${TEC_DATA:-}" "$here/../../../../shared/data" "$here/../../../shared/data"; do
  [ -z "$cup" ] && [ -n "$d" ] && [ -f "$d/cup_X.ply" ] && cup=$(cd "$d" && pwd)/cup_X.ply
done
[ -z "${2:-}" ] || [ -f "$cup" ] || { echo "cup-plan.sh: $cup: no such file" >&2; exit 66; }
mkdir -p "$out"
[ -n "$cup" ] && cup=$(cd "$(dirname "$cup")" && pwd)/$(basename "$cup")
cd "$out"
if [ -n "$cup" ]; then
  pose=${POSE:-0,0,0}
  cp "$cup" cup.ply
  if [ -f "${cup%.ply}.starts.csv" ]; then
    start="--starts ${cup%.ply}.starts.csv --start-index 0"
  elif [ -n "${START:-}" ]; then
    start="--start $START"
  else
    echo "cup-plan.sh: no ${cup%.ply}.starts.csv: give the agent's start as START=X,Y,Z" >&2
    exit 64
  fi
else
  pose=${POSE:-0.45,0,0.1,0,0,3.14159}
  start="--start -0.04,0,0.05"
  tec-synth --shape cylinder --radius 0.04 --height 0.1 --view -1,0,0 --target x -n 4000 -o cup.ply -q
fi
echo "cup-plan.sh: $(basename "${cup:-a tec-synth cup}") at $pose" >&2

# The surface and its target (the red marker the camera saw).
tec-laplace cup.ply --eigs 100 -o surface.h5 -q
tec-target surface.h5 --red-full -o target.h5 -q
# What the Panda reaches: per point, with the tool along the inward normal (30° of tilt allowed),
# within its joint limits and clear of the cup and the table; the map as a figure.
tec-track reach target.h5 --object-pose "$pose" -o reach.h5 --summary reach.json
# The target where the arm reaches (the summary says what is left out and the ε achievable), its coverage.
tec-target surface.h5 --red-full --reach reach.h5 -o reachable.h5 --summary target.json -q
# shellcheck disable=SC2086  # $start is two options
tec-cover reachable.h5 $start --steps 1000 -o run.h5 -q
tec-eval run.h5 --render reach.png --color-by reach --reach reach.h5 --title "in the Panda's reach, and the run" -q
# The same cup 35 cm farther out along x: the far side leaves the arm's reach.
tec-track reach target.h5 --object-pose "$(echo "$pose" | awk -F, -v OFS=, '{ $1 += 0.35; print }')" -o reach-far.h5 --summary reach-far.json
tec-eval run.h5 --render reach-far.png --color-by reach --reach reach-far.h5 --title "35 cm farther out" -q
# The joint trajectory along the run, to ROS: a motion stack executes plan.mcap (ros2 bag play), RViz
# shows its /tec/plan/path; the ROS 1 bag is the same.
tec-track plan --cover run.h5 --object-pose "$pose" -o plan.h5 --summary plan.json
tec-bag export plan.h5 -o plan.mcap
tec-bag export plan.h5 -o plan.bag -q
tec-bag list plan.mcap -q
# As it comes back from a motion stack: the trajectory read from the MCAP file, followed in the
# 1 kHz simulation (the arm pressing a sponge on the cup), and the coverage the arm achieved.
tec-bag plan plan.mcap -o from-mcap.h5
tec-track simulate --cover run.h5 --plan from-mcap.h5 --object-pose "$pose" -o sim.h5 --summary sim.json
tec-eval run.h5 --track sim.h5 --render arm.png --color-by arm --summary eval.json
