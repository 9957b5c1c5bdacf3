#!/usr/bin/env python3
"""A plan out to ROS and back (tec-bag export / tec-bag plan) against what a lab writes today
with Debian's python3-rosbag and h5py: read /plan, build one trajectory_msgs/JointTrajectory
and one nav_msgs/Path, write the bag; and read them back into arrays. Same run, alternating
which goes first; the Python bag must hold the same positions, velocities and poses as tec's
(the script fails otherwise). The MCAP export has no Debian peer: its times are reported alone.

Both sides are timed as whole processes (tec's tools; python3 with its imports).
Usage: plan_export.py TOOLS_DIR [--steps N] [--repeats R] [--smoke]
Exit 77 when python3-rosbag, python3-trajectory-msgs or python3-nav-msgs is missing."""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

try:
    import h5py
    import numpy as np
    import rosbag
    import rospy
    from nav_msgs.msg import Path
    from geometry_msgs.msg import PoseStamped
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
except ImportError as e:
    print(f"plan_export.py: skipped: {e.name} missing (python3-rosbag, python3-trajectory-msgs, python3-nav-msgs)", file=sys.stderr)
    sys.exit(77)

# A side of the comparison as its own process, as tec's is (interpreter and imports counted).
if len(sys.argv) == 4 and sys.argv[1] in ("--python-export", "--python-import"):
    pass  # handled below, once the functions exist
ap = argparse.ArgumentParser()
ap.add_argument("tools")
ap.add_argument("--steps", type=int, default=10000)
ap.add_argument("--repeats", type=int, default=5)
ap.add_argument("--smoke", action="store_true", help="300 steps, 1 repeat: that both sides run and agree")
a = ap.parse_args() if not sys.argv[1].startswith("--python-") else None
if a and a.smoke:
    a.steps, a.repeats = 300, 1
tool = lambda name: os.path.join(a.tools, name)


def run(*cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def python_export(plan, out):
    with h5py.File(plan, "r") as f:
        t, q, dq, tool_pose = (f["/plan/" + k][()] for k in ("t", "q", "dq", "tool_pose"))
        names = f["/plan"].attrs["joint_names"].split(",")
        frame = f["/plan"].attrs["frame"]
    m = JointTrajectory()
    m.header.frame_id = frame
    m.joint_names = names
    path = Path()
    path.header.frame_id = frame
    for k in range(len(t)):
        d = rospy.Duration.from_sec(t[k])
        m.points.append(JointTrajectoryPoint(positions=list(q[k]), velocities=list(dq[k]), time_from_start=d))
        p = PoseStamped()
        p.header.seq, p.header.frame_id, p.header.stamp = k, frame, rospy.Time(d.secs, d.nsecs)
        (p.pose.position.x, p.pose.position.y, p.pose.position.z, p.pose.orientation.x, p.pose.orientation.y,
         p.pose.orientation.z, p.pose.orientation.w) = tool_pose[k]
        path.poses.append(p)
    with rosbag.Bag(out, "w") as b:
        at = rospy.Time(0, 1)
        b.write("/tec/plan/joint_trajectory", m, at)
        b.write("/tec/plan/path", path, at)


def python_import(bag):
    with rosbag.Bag(bag) as b:
        for topic, m, _ in b.read_messages():
            if topic.endswith("joint_trajectory"):
                q = np.array([p.positions for p in m.points])
                dq = np.array([p.velocities for p in m.points])
                t = np.array([p.time_from_start.to_sec() for p in m.points])
            else:
                tool_pose = np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z, p.pose.orientation.x,
                                       p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w] for p in m.poses])
    return t, q, dq, tool_pose


if a is None:
    if sys.argv[1] == "--python-export":
        python_export(sys.argv[2], sys.argv[3])
    else:
        python_import(sys.argv[2])
    sys.exit(0)


def python_process(mode, *args):
    run(sys.executable, os.path.abspath(__file__), mode, *args)


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


with tempfile.TemporaryDirectory() as d:
    j = lambda n: os.path.join(d, n)
    run(tool("tec-synth"), "-o", j("s.ply"), "--shape", "square", "--size", "0.2", "-n", "1500", "--target", "disk", "-q")
    run(tool("tec-laplace"), j("s.ply"), "--eigs", "40", "-o", j("l.h5"), "-q")
    run(tool("tec-target"), j("l.h5"), "--red-full", "-o", j("t.h5"), "-q")
    run(tool("tec-cover"), j("t.h5"), "--start", "0,0,0", "--steps", str(a.steps), "-o", j("c.h5"), "-q")
    run(tool("tec-track"), "plan", "--cover", j("c.h5"), "-o", j("p.h5"), "-q")
    times = {k: [] for k in ("tec export bag", "python export bag", "tec export mcap", "tec import bag", "python import bag", "tec import mcap")}
    for r in range(a.repeats):
        order = [0, 1] if r % 2 == 0 else [1, 0]
        for side in order:
            if side == 0:
                times["tec export bag"].append(timed(lambda: run(tool("tec-bag"), "export", j("p.h5"), "-o", j("tec.bag"), "-q")))
                times["tec import bag"].append(timed(lambda: run(tool("tec-bag"), "plan", j("tec.bag"), "-o", j("back.h5"), "-q")))
            else:
                times["python export bag"].append(timed(lambda: python_process("--python-export", j("p.h5"), j("py.bag"))))
                times["python import bag"].append(timed(lambda: python_process("--python-import", j("py.bag"), "-")))
        times["tec export mcap"].append(timed(lambda: run(tool("tec-bag"), "export", j("p.h5"), "-o", j("tec.mcap"), "-q")))
        times["tec import mcap"].append(timed(lambda: run(tool("tec-bag"), "plan", j("tec.mcap"), "-o", j("back2.h5"), "-q")))
    # The two bags hold the same plan (rospy truncates a time to the nanosecond, tec rounds it).
    t1, q1, dq1, p1 = python_import(j("tec.bag"))
    t2, q2, dq2, p2 = python_import(j("py.bag"))
    with h5py.File(j("back.h5"), "r") as f:
        same_tec_reader = np.array_equal(f["/plan/q"][()], q2) and np.array_equal(f["/plan/tool_pose"][()], p2)
    if not (np.array_equal(q1, q2) and np.array_equal(dq1, dq2) and np.array_equal(p1, p2) and np.abs(t1 - t2).max() <= 1.5e-9 and same_tec_reader):
        print("plan_export.py: FAIL: the Python bag and tec's differ", np.array_equal(q1, q2), np.array_equal(dq1, dq2), np.array_equal(p1, p2), np.abs(t1 - t2).max(), same_tec_reader, file=sys.stderr)
        sys.exit(1)
    print(f"{a.steps}-step run, {len(t1)} trajectory points, {a.repeats} repeats; bag sizes tec {os.path.getsize(j('tec.bag'))} B, "
          f"python {os.path.getsize(j('py.bag'))} B, MCAP {os.path.getsize(j('tec.mcap'))} B")
    print("| | median | min | max |\n|---|---|---|---|")
    for k, v in times.items():
        print(f"| {k} | {statistics.median(v):.3f} s | {min(v):.3f} s | {max(v):.3f} s |")
    for op in ("export", "import"):
        ratios = [p / t for p, t in zip(times[f"python {op} bag"], times[f"tec {op} bag"])]
        print(f"python / tec, {op} (per repeat): median {statistics.median(ratios):.1f}, range {min(ratios):.1f}–{max(ratios):.1f}")
