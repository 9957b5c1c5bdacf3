#!/bin/sh
# README's worked example from a capture to a motion stack (share/tec/examples/cup-plan.sh) as a
# test: it runs end to end on the authors' cup (or, without ../shared/data, a tec-synth cup), and
# its numbers are the right ones: the cup as captured is all in the Panda's reach and 35 cm
# farther out only partly; the plan puts the tool within 0.5 mm and 2° of the run at the run's
# timing; the MCAP file holds the trajectory and the path; the plan read back from it is followed
# in simulation from the segments found on the surface, pressing with the desired force and
# achieving the plan's coverage.
# Usage: cup_plan.sh TOOLS_DIR WORK_DIR
set -eu
tools=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$2"
mkdir -p "$2"
out=$(cd "$2" && pwd)
rc=0
TEC_BIN=$tools sh "$here/share/tec/examples/cup-plan.sh" "$out" > "$out/stdout" 2> "$out/stderr" || rc=$?
[ "$rc" = 0 ] || { cat "$out/stderr" >&2; echo "cup_plan: FAIL: the example exited $rc" >&2; exit 1; }
py=${PYTHON:-/usr/bin/python3}
[ -x "$py" ] || py=python3
"$py" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
j = lambda f: json.load(open(f"{out}/{f}"))
fail = []
reach, far, target, plan, sim, ev = j("reach.json"), j("reach-far.json"), j("target.json"), j("plan.json"), j("sim.json"), j("eval.json")
if reach["reachable_share"] != 1.0: fail.append(f"reach as captured {reach['reachable_share']}")
if not 0.5 < far["reachable_share"] < 0.95: fail.append(f"reach 35 cm farther {far['reachable_share']}")
if target["reach"]["target_mass_left_out"] != 0.0: fail.append("target mass left out as captured")
if not plan["worst_position_m"] < 5e-4 or not plan["worst_angle_deg"] < 2: fail.append(f"plan off the path {plan['worst_position_m']} m {plan['worst_angle_deg']} deg")
if plan["slowdown"] != 1.0 or plan["segments"]["contact"] != 1000: fail.append(f"plan timing {plan['slowdown']} {plan['segments']}")
if sim["plan"]["segments_from"] != "surface" or sim["plan"]["followed"] != 1000: fail.append(f"simulation followed {sim['plan']}")
if sim["force_within_15_percent"] < 0.99 or sim["loss_of_contact_samples"] != 0: fail.append(f"force {sim['force_within_15_percent']}")
if sim["axis_within_3_degrees"] < 0.9: fail.append(f"axis {sim['axis_within_3_degrees']}")
a = ev["track"]["achieved"]
if abs(a["epsilon_p"] - a["plan_epsilon_p"]) > 0.02: fail.append(f"achieved {a['epsilon_p']} against the plan's {a['plan_epsilon_p']}")
listed = open(f"{out}/stdout").read()
for t in ("/tec/plan/joint_trajectory  trajectory_msgs/msg/JointTrajectory", "/tec/plan/path              nav_msgs/msg/Path"):
    if t not in listed: fail.append("tec-bag list does not show " + t)
if fail:
    print("cup_plan: FAIL: " + "; ".join(fail), file=sys.stderr)
    sys.exit(1)
print(f"cup_plan: reach {far['reachable_share']:.3f} farther out; plan within {plan['worst_position_m']*1000:.2f} mm; "
      f"simulated from MCAP: force {sim['force_within_15_percent']:.3f}, axis {sim['axis_within_3_degrees']:.3f}; ε_p {a['epsilon_p']:.3f}")
PY
