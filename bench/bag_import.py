#!/usr/bin/python3
"""tec-bag log against the Python a lab writes today (rosbag + numpy + h5py), same run, alternating.

Writes a bag of a Panda run (joint states with the two finger joints, a 1 kHz F/T sensor whose
clock is offset from the joints'), imports it both ways, checks that the logs agree and prints
the times, their ratio with its spread, the CPU and the load. Exit 77 when python3-rosbag is
missing (the test is then skipped).

  bench/bag_import.py --bin build/tools --seconds 60 --repeats 5
"""
import argparse
import json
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
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState
except ImportError as e:  # Debian's python3-rosbag, python3-sensor-msgs, python3-geometry-msgs
    print(f"bag_import: skipped: {e}", file=sys.stderr)
    sys.exit(77)

JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
T0 = 1702900000 * 10**9 + 250000000


def write_bag(path, seconds):
    n = int(seconds * 1000)
    b = rosbag.Bag(path, "w")
    q0 = np.array([0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4])
    for k in range(n):
        t = k * 1e-3
        ns = T0 + k * 1000000
        s = rospy.Time(ns // 10**9, ns % 10**9)
        j = JointState()
        j.header.stamp = s
        j.name = ["panda_finger_joint1"] + JOINTS[::-1] + ["panda_finger_joint2"]
        q = q0 + 0.05 * np.sin(1.3 * t + np.arange(7))
        dq = 0.065 * np.cos(1.3 * t + np.arange(7))
        j.position = [0.04] + list(q[::-1]) + [0.04]
        j.velocity = [0.0] + list(dq[::-1]) + [0.0]
        b.write("/joint_states", j, s)
        ws = ns + 300000  # the sensor's own clock, 0.3 ms later
        w = WrenchStamped()
        w.header.stamp = rospy.Time(ws // 10**9, ws % 10**9)
        w.header.frame_id = "panda_link8"
        w.wrench.force.x, w.wrench.force.y, w.wrench.force.z = 0.1 * np.sin(t), 0.2, 5 + np.sin(3 * t)
        w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z = 0.01, -0.02 * t, 0.03
        b.write("/ft_sensor/wrench", w, w.header.stamp)
    b.close()


def python_import(bag_path, out):
    """What a user writes without tec-bag: read, reorder, negate, interpolate, write."""
    jt, q, dq, wt, w = [], [], [], [], []
    with rosbag.Bag(bag_path) as b:
        for topic, m, _ in b.read_messages(topics=["/joint_states", "/ft_sensor/wrench"]):
            if topic == "/joint_states":
                idx = [m.name.index(n) for n in JOINTS]
                jt.append(m.header.stamp.to_nsec())
                q.append([m.position[i] for i in idx])
                dq.append([m.velocity[i] for i in idx])
            else:
                f, tq = m.wrench.force, m.wrench.torque
                wt.append(m.header.stamp.to_nsec())
                w.append([-tq.x, -tq.y, -tq.z, -f.x, -f.y, -f.z])
    jt, wt = np.array(jt, dtype=np.int64), np.array(wt, dtype=np.int64)
    keep = (jt >= wt[0]) & (jt <= wt[-1])
    t0 = jt[keep][0]
    t = (jt[keep] - t0) * 1e-9
    wx = (wt - t0) * 1e-9
    w = np.array(w)
    wi = np.stack([np.interp(t, wx, w[:, c]) for c in range(6)], axis=1)
    with h5py.File(out, "w") as f:
        f["/track/t"] = t
        f["/track/q"] = np.array(q)[keep]
        f["/track/dq"] = np.array(dq)[keep]
        f["/track/wrench_measured"] = wi


def timed(fn):
    s = time.perf_counter()
    fn()
    return time.perf_counter() - s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--work", default=None)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="tec-bag-bench-")
    os.makedirs(work, exist_ok=True)
    bag = os.path.join(work, "run.bag")
    write_bag(bag, a.seconds)
    tec = [os.path.join(a.bin, "tec-bag"), "log", bag, "-o", os.path.join(work, "tec.h5"), "-q"]
    py_out = os.path.join(work, "py.h5")
    tec_s, py_s = [], []
    for r in range(a.repeats):  # alternating, so both see the same machine
        order = [("tec", lambda: subprocess.run(tec, check=True)), ("py", lambda: python_import(bag, py_out))]
        if r % 2:
            order.reverse()
        for name, fn in order:
            (tec_s if name == "tec" else py_s).append(timed(fn))
    with h5py.File(os.path.join(work, "tec.h5")) as f, h5py.File(py_out) as g:
        for d in ["/track/t", "/track/q", "/track/dq", "/track/wrench_measured"]:
            diff = float(np.max(np.abs(f[d][:] - g[d][:])))
            if diff > 1e-9:
                print(f"bag_import: {d} differs by {diff}", file=sys.stderr)
                sys.exit(1)
    ratios = [p / t for p, t in zip(py_s, tec_s)]
    cpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    model = next((l.split(":", 1)[1].strip() for l in cpu.splitlines() if l.startswith("Model name")), "?")
    print(json.dumps({
        "messages": int(a.seconds * 2000),
        "bag_mb": round(os.path.getsize(bag) / 1e6, 1),
        "tec_s": {"median": statistics.median(tec_s), "min": min(tec_s), "max": max(tec_s)},
        "python_s": {"median": statistics.median(py_s), "min": min(py_s), "max": max(py_s)},
        "speedup": {"median": statistics.median(ratios), "min": min(ratios), "max": max(ratios)},
        "logs_agree_within": 1e-9,
        "cpu": model,
        "load_1min_at_end": os.getloadavg()[0],
    }, indent=1))


if __name__ == "__main__":
    main()
