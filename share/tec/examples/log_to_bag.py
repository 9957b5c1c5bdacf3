#!/usr/bin/python3
"""The ROS 1 bags a lab records, made from tec files for the README's worked example.

  log_to_bag.py cloud capture.ply camera.bag   # the camera's view of the object
  log_to_bag.py log robot.h5 run.bag           # the arm's run (a tec-track simulate log)

camera.bag: /camera/depth/points, one sensor_msgs/PointCloud2 of the capture in the camera's
frame (float32 x y z and packed rgb, as a depth camera's driver publishes it).
run.bag: /joint_states (sensor_msgs/JointState at the log's 1 kHz: the seven arm joints with the
gripper's two among them, positions, velocities, and as effort the torques the controller
applied) and /ft_sensor/wrench (geometry_msgs/WrenchStamped in panda_link8: what acts on the
sensor, force first, as a sensor driver publishes it: minus what the tool exerts).
Exit 77 when python3-rosbag or h5py is missing.
"""
import struct
import sys

try:
    import h5py
    import numpy as np
    import rosbag
    import rospy
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState, PointCloud2, PointField
except ImportError as e:  # Debian's python3-rosbag, python3-sensor-msgs, python3-geometry-msgs, python3-h5py
    print(f"log_to_bag: skipped: {e}", file=sys.stderr)
    sys.exit(77)

JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
T0 = 1766570000 * 10**9  # the run's first stamp (ns since 1970)


def stamp(ns):
    return rospy.Time(int(ns) // 10**9, int(ns) % 10**9)


def read_ply_xyz_rgb(path):
    """The capture tec-synth wrote: binary little-endian PLY, vertex x y z (float) and red green blue."""
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line == "end_header":
                break
        n = next(int(l.split()[2]) for l in header if l.startswith("element vertex"))
        props = []
        in_vertex = False
        for l in header:
            if l.startswith("element"):
                in_vertex = l.startswith("element vertex")
            elif l.startswith("property") and in_vertex:
                props.append((l.split()[1], l.split()[2]))
        codes = {"float": "f4", "double": "f8", "uchar": "u1", "uint8": "u1", "float32": "f4", "float64": "f8"}
        dtype = np.dtype([(name, "<" + codes[t]) for t, name in props])
        v = np.frombuffer(f.read(n * dtype.itemsize), dtype=dtype, count=n)
    xyz = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(np.float32)
    rgb = np.stack([v["red"], v["green"], v["blue"]], axis=1).astype(np.uint32) if "red" in v.dtype.names else None
    return xyz, rgb


def cloud_message(xyz, rgb, ns):
    m = PointCloud2()
    m.header.stamp = stamp(ns)
    m.header.frame_id = "camera_depth_optical_frame"
    m.height, m.width = 1, len(xyz)
    m.fields = [PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1) for i, n in enumerate(["x", "y", "z", "rgb"])]
    m.is_bigendian, m.point_step, m.is_dense = False, 16, True
    m.row_step = 16 * len(xyz)
    packed = np.zeros(len(xyz), dtype=np.uint32) if rgb is None else (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]
    rec = np.zeros(len(xyz), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<u4")])
    rec["x"], rec["y"], rec["z"], rec["rgb"] = xyz[:, 0], xyz[:, 1], xyz[:, 2], packed
    m.data = rec.tobytes()
    return m


def write_cloud(ply_path, bag_path):
    xyz, rgb = read_ply_xyz_rgb(ply_path)
    with rosbag.Bag(bag_path, "w") as bag:
        bag.write("/camera/depth/points", cloud_message(xyz, rgb, T0), stamp(T0))


def write_log(log_path, bag_path):
    with h5py.File(log_path, "r") as f:
        t, q, dq = f["/track/t"][()], f["/track/q"][()], f["/track/dq"][()]
        tau, w = f["/track/tau_applied"][()], f["/track/wrench_measured"][()]  # w: (torque, force) the tool exerts
    with rosbag.Bag(bag_path, "w") as bag:
        for k in range(len(t)):
            ns = T0 + 60 * 10**9 + int(round(t[k] * 1e9))  # a minute after the capture
            j = JointState()
            j.header.stamp = stamp(ns)
            j.name = ["panda_finger_joint1"] + JOINTS[::-1] + ["panda_finger_joint2"]  # any order: matched by name
            j.position = [0.04] + list(q[k][::-1]) + [0.04]
            j.velocity = [0.0] + list(dq[k][::-1]) + [0.0]
            j.effort = [0.0] + list(tau[k][::-1]) + [0.0]
            bag.write("/joint_states", j, stamp(ns))
            s = WrenchStamped()
            s.header.stamp = stamp(ns)
            s.header.frame_id = "panda_link8"
            s.wrench.torque.x, s.wrench.torque.y, s.wrench.torque.z = -w[k][0], -w[k][1], -w[k][2]
            s.wrench.force.x, s.wrench.force.y, s.wrench.force.z = -w[k][3], -w[k][4], -w[k][5]
            bag.write("/ft_sensor/wrench", s, stamp(ns))


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("cloud", "log"):
        print(__doc__, file=sys.stderr)
        sys.exit(64)
    (write_cloud if sys.argv[1] == "cloud" else write_log)(sys.argv[2], sys.argv[3])


if __name__ == "__main__":
    main()
