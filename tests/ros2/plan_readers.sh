#!/bin/sh
# A plan exported by tec-bag read by independent readers: the ROS 1 bag by ROS's own Python
# rosbag (read_plan_bag.py), the MCAP file by @mcap/core and @foxglove's CDR reader
# (read_plan.mjs, pinned by package-lock.json here, installed into the work folder), both
# compared with the plan's CSV. Exit 77 when python3-rosbag or npm is missing.
# Usage: plan_readers.sh TOOLS_DIR WORK_DIR
set -eu
tools=$(cd "$1" && pwd)
mkdir -p "$2"
work=$(cd "$2" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" -c "import rosbag" 2>/dev/null || { echo "plan_readers: python3-rosbag missing" >&2; exit 77; }
command -v npm >/dev/null 2>&1 || { echo "plan_readers: npm missing" >&2; exit 77; }
cp "$here/package.json" "$here/package-lock.json" "$work/"
(cd "$work" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error) || { echo "plan_readers: FAIL: npm ci" >&2; exit 1; }
d="$work/run"
rm -rf "$d"
mkdir -p "$d"
"$tools/tec-synth" -o "$d/s.ply" --shape square --size 0.2 -n 1500 --target disk -q
"$tools/tec-laplace" "$d/s.ply" --eigs 40 -o "$d/l.h5" -q
"$tools/tec-target" "$d/l.h5" --red-full -o "$d/t.h5" -q
"$tools/tec-cover" "$d/t.h5" --start 0,0,0 --steps 300 -o "$d/c.h5" -q
for arm in panda ur5e; do
  "$tools/tec-track" plan --cover "$d/c.h5" --arm "$arm" -o "$d/$arm.h5" --csv "$d/$arm.csv" -q
  "$tools/tec-bag" export "$d/$arm.h5" -o "$d/$arm.bag" -q
  "$tools/tec-bag" export "$d/$arm.h5" -o "$d/$arm.mcap" -q
  "$py" "$here/read_plan_bag.py" "$d/$arm.bag" "$d/$arm.csv"
  ROS2FIX_PREFIX="$work" node "$here/read_plan.mjs" "$d/$arm.mcap" "$d/$arm.csv"
done
echo "plan_readers: both arms' plans read back by rosbag and @mcap/core as written"
