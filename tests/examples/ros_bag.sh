#!/bin/sh
# README's "From a robot's ROS bag" as a test: share/tec/examples/ros-bag.sh runs end to end and
# its numbers are the right ones. The bag's run is a simulated Panda's, so the replay must give the
# torques it applied (to the small error of finding, from the first contact, when it began to
# follow the plan), with no warning; the arm's achieved coverage must be measured against the plan
# at the step it reached; and the camera's cloud must come out of its bag as it went in.
# Usage: ros_bag.sh TOOLS_DIR WORK_DIR     (exit 77: python3-rosbag missing)
set -eu
tools=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$2"
mkdir -p "$2"
out=$(cd "$2" && pwd)
rc=0
TEC_BIN=$tools sh "$here/share/tec/examples/ros-bag.sh" "$out" > "$out/stdout" 2> "$out/stderr" || rc=$?
[ "$rc" = 77 ] && { cat "$out/stderr" >&2; exit 77; }
[ "$rc" = 0 ] || { cat "$out/stderr" >&2; echo "ros_bag: FAIL: the example exited $rc" >&2; exit 1; }
py=${PYTHON:-/usr/bin/python3}
[ -x "$py" ] || py=python3
"$py" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
fail = []
r = json.load(open(out + "/replay.json"))
e = json.load(open(out + "/eval.json"))
if r["alignment"]["line_by"] != "follow": fail.append("replay aligned by " + r["alignment"]["line_by"])
if not r["alignment"]["following_from"].startswith("the first contact"): fail.append("following from " + r["alignment"]["following_from"])
if not r["rms_difference_to_applied_nm"] < 0.01: fail.append(f"replay torques {r['rms_difference_to_applied_nm']} N·m RMS from the applied")
if r["warnings"]: fail.append("replay warned: " + "; ".join(r["warnings"]))
if r["settings"]["object_pose_from"] != "log": fail.append("object pose from " + r["settings"]["object_pose_from"])
a = e["track"]["achieved"]
if not 40 <= a["plan_step"] <= 60: fail.append(f"the arm reached plan step {a['plan_step']} (60 simulated)")
if not a["plan_epsilon_p"] <= a["epsilon_p"] < 1: fail.append(f"arm eps_p {a['epsilon_p']} against the plan's {a['plan_epsilon_p']}")
if not a["time_in_contact_s"] > 50: fail.append(f"{a['time_in_contact_s']} s in contact")
if e["render"]["steps"] != [0, a["plan_step"]]: fail.append(f"--color-by arm drew steps {e['render']['steps']}")
if fail:
    print("ros_bag: FAIL\n  " + "\n  ".join(fail), file=sys.stderr)
    sys.exit(1)
print(f"ros_bag: ok (replay {r['rms_difference_to_applied_nm']:.2g} N·m RMS from the applied, arm eps_p {a['epsilon_p']:.3f} vs plan {a['plan_epsilon_p']:.3f} at step {a['plan_step']})")
PY
# The capture came out of the camera's bag as the camera saw it (float32, as PointCloud2 holds it).
"$tools/tec-info" "$out/capture.ply" --json > "$out/capture.json"
grep -q '"points": 4000' "$out/capture.json" || { echo "ros_bag: FAIL: the capture from camera.bag is not 4000 points" >&2; exit 1; }
