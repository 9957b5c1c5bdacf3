#!/bin/sh
# The acceptance figures of `tec-track simulate` on the authors' cup and plate (../shared/data,
# every published start) and on a tec-synth cylinder: a Markdown table, one row per run.
# Usage: bench/accept_simulate.sh [STEPS] [DATA_DIR]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
T="$root/build/tools"
steps=${1:-60}
data=${2:-$root/../shared/data}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
echo "| surface | start | force ±15 % | axis ≤ 3° | contact ≤ r_a | lost samples | beyond joint limits | torque clipped | worst axis (°) |"
echo "|---|---|---|---|---|---|---|---|---|"
row() {
  /usr/bin/env python3 - "$1" "$2" "$3" <<'PY'
import json, sys
s = json.load(open(sys.argv[3]))
pc = lambda k: "%.1f %%" % (100 * s[k])
print("| %s | %s | %s | %s | %s | %d | %d | %d | %.1f |" % (sys.argv[1], sys.argv[2], pc("force_within_15_percent"),
      pc("axis_within_3_degrees"), pc("contact_within_agent_radius"), s["loss_of_contact_samples"],
      s["samples_beyond_joint_limits"], s["samples_torque_clipped"], s["worst_axis_angle_deg"]))
PY
}
sh "$root/bench/cylinder_run.sh" "$d" 100 "$steps" 0.003 "$d/c.h5"
"$T/tec-track" simulate --cover "$d/c.h5" --steps "$steps" -o "$d/log.h5" --summary "$d/s.json" -q
row "tec-synth cylinder r 5 cm" "0.05,0,0.06" "$d/s.json"
if [ ! -f "$data/cup_X.ply" ]; then
  echo "($data absent: the authors' clouds skipped)" >&2
  exit 0
fi
for o in cup_X:0.0075 plate_shapes:0.015; do
  f=${o%%:*}
  r=${o#*:}
  "$T/tec-laplace" "$data/$f.ply" --voxel 0.003 -k 40 --eigs 200 -o "$d/$f.l.h5" -q
  "$T/tec-target" "$d/$f.l.h5" --red-full -o "$d/$f.t.h5" -q
  tail -n +2 "$data/$f.starts.csv" | while IFS= read -r start; do
    "$T/tec-cover" "$d/$f.t.h5" --start "$start" --radius "$r" --v-max 0.003 --a-max 0.003 --steps "$steps" -o "$d/c.h5" -q
    if "$T/tec-track" simulate --cover "$d/c.h5" --steps "$steps" -o "$d/log.h5" --summary "$d/s.json" -q 2>"$d/err"; then
      row "$f" "$start" "$d/s.json"
    else
      printf '| %s | %s | fails: %s |\n' "$f" "$start" "$(sed 's/^tec-track: error: //' "$d/err" | head -1)"
    fi
  done
done
