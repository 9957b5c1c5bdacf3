#!/bin/sh
# Wall time of `tec-track simulate` for a 1000-step coverage run (1000 s of robot time at
# 1 kHz) on a tec-synth cylinder; prints the acceptance figures. Usage: bench/bench_simulate.sh [STEPS]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
T="$root/build/tools"
steps=${1:-1000}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
sh "$root/bench/cylinder_run.sh" "$d" 100 "$steps" 0.003 "$d/c.h5"
start=$(date +%s.%N)
"$T/tec-track" simulate --cover "$d/c.h5" -o "$d/log.h5" --summary "$d/sim.json" -q
end=$(date +%s.%N)
awk -v a="$start" -v b="$end" 'BEGIN { printf "wall_s %.2f\n", b - a }'
cat "$d/sim.json"
