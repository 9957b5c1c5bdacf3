#!/bin/sh
# From a robot's ROS bag, end to end (README.md, "From a robot's ROS bag"): the bags a lab records,
# made here from a simulated Panda so that the example runs anywhere, then what the lab does with
# them: the capture from the camera's bag, the coverage plan on it, the arm's run imported from its
# bag, replayed against the plan, and the coverage the arm achieved.
#
#   sh share/tec/examples/ros-bag.sh [OUT]      (tools on PATH, or TEC_BIN=build/tools; OUT: ros-bag-example)
#
# Frames: the camera's cloud is in the camera's frame, and so are the plan's lines. POSE is the
# camera's pose in the arm's base frame (its extrinsic, hand-eye calibration: X,Y,Z in metres,
# then roll, pitch, yaw in radians): tec-bag log records it as the log's object pose, and replay
# and tec-eval put the plan where the arm met it. (tec-bag cloud --transform POSE would put the
# cloud itself in the base frame instead; the object pose is then the identity, given as 0,0,0.)
# Exit 77 when python3-rosbag is missing.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-ros-bag-example}
[ -n "${TEC_BIN:-}" ] && PATH=$(cd "$TEC_BIN" && pwd):$PATH
# Debian's python3, which has python3-rosbag (a pyenv or venv python3 earlier on PATH has not).
py=${PYTHON:-/usr/bin/python3}
[ -x "$py" ] || py=python3
"$py" -c 'import rosbag, h5py' 2>/dev/null || { echo "ros-bag.sh: skipped: python3-rosbag or python3-h5py missing" >&2; exit 77; }
mkdir -p "$out"
cd "$out"
POSE=0.5,0.05,0.12,0,0,0.3

# The lab's recordings (here made up): the camera's view of a cup with a red cross, as a bag ...
tec-synth --shape cylinder --radius 0.04 --height 0.1 --view -1,0,0 --target x -n 4000 -o cup.ply -q
"$py" "$here/log_to_bag.py" cloud cup.ply camera.bag
# ... and, after planning on it (below), the arm's run over the cup where POSE puts it.
plan() {
  tec-bag cloud camera.bag -o capture.ply -q                        # the PointCloud2, in the camera's frame
  tec-laplace capture.ply --eigs 100 -o capture.h5 -q
  tec-target capture.h5 --red-full -o target.h5 -q
  tec-cover target.h5 --start -0.04,0,0.05 --steps 300 -o plan.h5 -q
}
plan
tec-track simulate --cover plan.h5 --object-pose "$POSE" --steps 60 -o robot.h5 -q
"$py" "$here/log_to_bag.py" log robot.h5 run.bag
rm -f capture.ply capture.h5 target.h5 plan.h5 robot.h5 cup.ply

# What a lab does with its bags.
tec-bag list run.bag
plan
tec-bag log run.bag --effort applied --object-pose "$POSE" -o log.h5
tec-track replay --log log.h5 --cover plan.h5 -o replay.h5 --summary replay.json
tec-eval plan.h5 --track log.h5 --render arm.png --color-by arm --summary eval.json
