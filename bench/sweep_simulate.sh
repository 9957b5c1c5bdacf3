#!/bin/sh
# What breaks first when the arm-in-contact simulation is pushed: gains, sponge stiffness,
# force and speed varied one at a time from the defaults on a tec-synth cylinder (r = 5 cm)
# or on the coverage run given; prints a Markdown table of the acceptance figures.
# Usage: bench/sweep_simulate.sh [STEPS] [COVER.h5]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
T="$root/build/tools"
steps=${1:-60}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
if [ $# -ge 2 ]; then
  cover=$2
  fast=""
else
  sh "$root/bench/cylinder_run.sh" "$d" 60 "$steps" 0.003 "$d/c.h5"
  for x in 5 20; do
    sh "$root/bench/cylinder_run.sh" "$d" 60 "$steps" "$(awk -v x=$x 'BEGIN { print 0.003 * x }')" "$d/fast$x.h5"
  done
  cover="$d/c.h5"
  fast=yes
fi
echo "| variant | force ±15 % | axis ≤ 3° | contact ≤ r_a | lost samples | beyond joint limits | torque clipped | worst force error | worst axis (°) |"
echo "|---|---|---|---|---|---|---|---|---|"
row() {
  name=$1
  shift
  if "$T/tec-track" simulate --steps "$steps" -o "$d/log.h5" --summary "$d/s.json" -q "$@" 2>"$d/err"; then
    /usr/bin/env python3 - "$name" "$d/s.json" <<'PY' 2>/dev/null || awk -v n="$name" 'BEGIN { printf "| %s | (python3 needed for the figures) |\n", n }'
import json, sys
s = json.load(open(sys.argv[2]))
pc = lambda k: "%.1f %%" % (100 * s[k])
print("| %s | %s | %s | %s | %d | %d | %d | %.0f %% | %.1f |" % (sys.argv[1], pc("force_within_15_percent"),
      pc("axis_within_3_degrees"), pc("contact_within_agent_radius"), s["loss_of_contact_samples"],
      s["samples_beyond_joint_limits"], s["samples_torque_clipped"], 100 * s["worst_force_error_relative"],
      s["worst_axis_angle_deg"]))
PY
  else
    printf '| %s | fails: %s |\n' "$name" "$(sed 's/^tec-track: error: //' "$d/err" | head -1)"
  fi
}
row "defaults (3 kN/m, f_d 5 N, paper gains)" --cover "$cover"
for k in 10000 50000 200000 1000000; do row "sponge $((k / 1000)) kN/m" --cover "$cover" --sponge-stiffness $k; done
row "sponge damping 3 N·s/m" --cover "$cover" --sponge-damping 3
row "PID derivative filter 0.01 s" --cover "$cover" --derivative-filter 0.01
row "PID ×4 (K_p 2, K_i 20)" --cover "$cover" --kp 2 --ki 20
row "PID ×10 (K_p 5, K_i 50, K_d 5)" --cover "$cover" --kp 5 --ki 50 --kd 5
row "PID ×40 (K_p 20, K_i 200, K_d 20)" --cover "$cover" --kp 20 --ki 200 --kd 20
row "impedance K ×4, D ×2" --cover "$cover" --stiffness 120,120,120,3000,3000,1200 --damping 20,20,20,300,300,100
row "impedance K ×16, D ×4" --cover "$cover" --stiffness 480,480,480,12000,12000,4800 --damping 40,40,40,600,600,200
for f in 10 20 40; do row "f_d $f N" --cover "$cover" --force $f; done
row "friction μ 0.8" --cover "$cover" --friction 0.8
row "torque rate 100 N·m/s" --cover "$cover" --torque-rate 100
row "F/T noise 0.2 N, 0.01 N·m" --cover "$cover" --force-noise 0.2 --torque-noise 0.01
if [ -n "$fast" ]; then
  row "agent 5× faster (15 mm/s)" --cover "$d/fast5.h5"
  row "agent 20× faster (60 mm/s)" --cover "$d/fast20.h5"
fi
exit 0
