#!/usr/bin/env python3
"""Reads a plan that tec-bag export wrote as a ROS 1 bag with ROS's own Python reader (Debian's
python3-rosbag: the message classes built from the definitions the bag carries) and compares it
with the plan's CSV (tec-track plan --csv): joint names, positions, velocities, times to the
nanosecond, the tool's poses, frames. Exit 77 when rosbag is not installed.
Usage: read_plan_bag.py PLAN.bag PLAN.csv"""
import csv
import sys

try:
    import rosbag
except ImportError:
    print("read_plan_bag.py: python3-rosbag is not installed", file=sys.stderr)
    sys.exit(77)

bag_file, csv_file = sys.argv[1:3]
rows = list(csv.reader(open(csv_file)))
head, rows = rows[0], [[float(v) for v in r] for r in rows[1:]]
n = sum(1 for h in head if h.startswith("q") and h[1:].isdigit())
fail = []
seen = {}
with rosbag.Bag(bag_file) as bag:
    for topic, msg, _ in bag.read_messages():
        seen[msg._type] = topic
        if msg._type == "trajectory_msgs/JointTrajectory":
            if len(msg.joint_names) != n or len(msg.points) != len(rows):
                fail.append(f"{len(msg.joint_names)} joints and {len(msg.points)} points for {n} and {len(rows)}")
                continue
            for k, (p, r) in enumerate(zip(msg.points, rows)):
                if list(p.positions) != r[1:1 + n] or list(p.velocities) != r[1 + n:1 + 2 * n]:
                    fail.append(f"point {k}: positions or velocities differ")
                if p.time_from_start.to_nsec() != round(r[0] * 1e9):
                    fail.append(f"point {k}: time_from_start {p.time_from_start.to_nsec()} ns against {r[0]} s")
        elif msg._type == "nav_msgs/Path":
            if len(msg.poses) != len(rows):
                fail.append(f"{len(msg.poses)} poses for {len(rows)} samples")
                continue
            for k, (p, r) in enumerate(zip(msg.poses, rows)):
                o = p.pose.orientation
                got = [p.pose.position.x, p.pose.position.y, p.pose.position.z, o.x, o.y, o.z, o.w]
                if got != r[1 + 2 * n:8 + 2 * n] or p.header.frame_id != msg.header.frame_id:
                    fail.append(f"pose {k} differs")
if sorted(seen) != ["nav_msgs/Path", "trajectory_msgs/JointTrajectory"]:
    fail.append(f"message types {sorted(seen)}")
if fail:
    print(f"read_plan_bag.py: {bag_file}: " + "; ".join(fail[:5]), file=sys.stderr)
    sys.exit(1)
print(f"read_plan_bag.py: {bag_file}: {len(rows)} points and poses as in the CSV")
