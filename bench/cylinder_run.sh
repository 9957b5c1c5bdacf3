#!/bin/sh
# The arm benchmarks' scene: a coverage run on a tec-synth cylinder (r = 5 cm, 6000 points, a
# red X), the agent from (0.05, 0, 0.06) with r_a 7.5 mm at SPEED m/step (and m/step²).
# The cloud, its EIGS eigenpairs and the target are made once per DIR.
# Usage: bench/cylinder_run.sh DIR EIGS STEPS SPEED OUT.h5
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
T="$root/build/tools"
d=$1 eigs=$2 steps=$3 speed=$4 out=$5
if [ ! -f "$d/t.h5" ]; then
  "$T/tec-synth" --shape cylinder --radius 0.05 --height 0.12 -n 6000 --target x -o "$d/s.ply" -q
  "$T/tec-laplace" "$d/s.ply" -o "$d/l.h5" --eigs "$eigs" -q
  "$T/tec-target" "$d/l.h5" --red-full -o "$d/t.h5" -q
fi
"$T/tec-cover" "$d/t.h5" --start 0.05,0,0.06 --radius 0.0075 --v-max "$speed" --a-max "$speed" --steps "$steps" -o "$out" -q
