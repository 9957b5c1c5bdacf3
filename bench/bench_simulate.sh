#!/bin/sh
# Wall time of `tec-track simulate` for a 1000-step coverage run (1000 s of robot time at
# 1 kHz) on a tec-synth cylinder; prints the acceptance figures. Usage: bench/bench_simulate.sh [STEPS]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
T="$root/build/tools"
steps=${1:-1000}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$T/tec-synth" --shape cylinder --radius 0.05 --height 0.12 -n 6000 --target x -o "$d/s.ply" -q
"$T/tec-laplace" "$d/s.ply" -o "$d/l.h5" --eigs 100 -q
"$T/tec-target" "$d/l.h5" --red-full -o "$d/t.h5" -q
"$T/tec-cover" "$d/t.h5" --start 0.05,0,0.06 --radius 0.0075 --v-max 0.003 --a-max 0.003 --steps "$steps" -o "$d/c.h5" -q
start=$(date +%s.%N)
"$T/tec-track" simulate --cover "$d/c.h5" -o "$d/log.h5" --summary "$d/sim.json" -q
end=$(date +%s.%N)
awk -v a="$start" -v b="$end" 'BEGIN { printf "wall_s %.2f\n", b - a }'
cat "$d/sim.json"
