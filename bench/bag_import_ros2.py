#!/usr/bin/python3
"""tec-bag on ROS 2 bags against the same content as a ROS 1 bag.

Writes the 60-s Panda bag of bench/bag_import.py (ROS 1, 1 kHz joint states + 1 kHz wrench),
dumps it message by message, converts it (bench/ros2_from_ros1.mjs, Foxglove's MCAP and ROS 2
CDR libraries) into a rosbag2 MCAP file (zstd chunks of 768 KiB) and a rosbag2 sqlite3 .db3
(same topics, same stamps, log times = the ROS 1 receive times), checks that `tec-bag log`
gives the same log from all three (tec-diff --ignore source), then times `tec-bag log` and
`tec-bag list` on each, alternating the order every repeat, and prints medians, spreads,
ROS2/ROS1 ratios per repeat, file sizes, the CPU and the load before and after.

  bench/bag_import_ros2.py --bin build/tools --seconds 60 --repeats 5

Exit 77 when python3-rosbag is missing or node / the modules under $ROS2FIX_PREFIX
(default /tmp/ros2fix, see tests/ros2/README.md) are not there; 1 when the logs differ.
"""
import argparse
import json
import os
import resource
import shutil
import sqlite3
import statistics
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "tests", "ros2"))
from bag_import import write_bag  # noqa: E402  (exits 77 without python3-rosbag)
import genpy  # noqa: E402
import rosbag  # noqa: E402
from write_db3 import CREATE, METADATA_VERSION, SCHEMA_VERSION  # noqa: E402  (rosbag2 Jazzy statements)

PREFIX = os.environ.get("ROS2FIX_PREFIX", "/tmp/ros2fix")


def to_ros2(v):
    """A genpy message as the JSON the ROS 2 CDR writer takes: Header without seq, times as
    {sec, nanosec}."""
    if isinstance(v, genpy.Message):
        return {s: to_ros2(getattr(v, s)) for s in v.__slots__
                if not (v._type == "std_msgs/Header" and s == "seq")}
    if isinstance(v, (genpy.Time, genpy.Duration)):
        return {"sec": v.secs, "nanosec": v.nsecs}
    if isinstance(v, (list, tuple)):
        return [to_ros2(x) for x in v]
    if isinstance(v, bytes):
        raise ValueError("uint8[] fields are not needed by this benchmark")
    return v


def dump(bag_path, out):
    """One JSON line per message of the ROS 1 bag, in the bag's time order. Floats are written
    with repr, which round-trips exactly through JSON.parse."""
    with rosbag.Bag(bag_path) as b:
        info = b.get_type_and_topic_info().topics
        names = sorted(info)
        idx = {t: i for i, t in enumerate(names)}
        with open(out, "w") as f:
            f.write(json.dumps({"topics": [{"topic": t, "type": info[t].msg_type} for t in names]}) + "\n")
            n = 0
            for topic, m, t in b.read_messages():
                f.write(json.dumps([idx[topic], str(t.to_nsec()), to_ros2(m)], separators=(",", ":")) + "\n")
                n += 1
    return n


def metadata_inner(meta):
    """rosbag2 (Jazzy, version 8) metadata as the sqlite3 plugin stores it: YAML::Dump of the
    BagMetadata node, no top-level key."""
    topics = "\n".join(f"""  - topic_metadata:
      name: {t['topic']}
      type: {t['type']}
      serialization_format: cdr
      offered_qos_profiles: ""
      type_description_hash: ""
    message_count: {t['count']}""" for t in meta["topics"])
    start, end = int(meta["start_ns"]), int(meta["end_ns"])
    return f"""version: {METADATA_VERSION}
storage_identifier: sqlite3
duration:
  nanoseconds: {end - start}
starting_time:
  nanoseconds_since_epoch: {start}
message_count: {meta['messages']}
topics_with_message_count:
{topics}
compression_format: ""
compression_mode: ""
relative_file_paths:
  - run_0.db3
files:
  - path: run_0.db3
    starting_time:
      nanoseconds_since_epoch: {start}
    duration:
      nanoseconds: {end - start}
    message_count: {meta['messages']}
custom_data: ~
ros_distro: jazzy"""


def write_db3(payloads, meta, db_path):
    """rosbag2_storage_sqlite3's layout (schema version 3) with SQLite's defaults (4 KiB pages,
    as rosbag2), rows in recording order, one transaction, no VACUUM."""
    if os.path.exists(db_path):
        os.remove(db_path)
    con = sqlite3.connect(db_path, isolation_level=None)
    con.execute("BEGIN;")
    for stmt in CREATE:
        con.execute(stmt)
    con.execute("INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)", (SCHEMA_VERSION, "jazzy"))
    for t in meta["topics"]:
        con.execute("INSERT INTO topics(name, type, serialization_format, offered_qos_profiles, "
                    "type_description_hash) VALUES (?, ?, ?, ?, ?)", (t["topic"], t["type"], "cdr", "", ""))
    data = open(payloads, "rb").read()

    def rows():
        p = 0
        while p < len(data):
            tid, ts, n = struct.unpack_from("<HqI", data, p)
            yield ts, tid, data[p + 14:p + 14 + n]
            p += 14 + n

    con.executemany("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);", rows())
    con.execute("INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)",
                (METADATA_VERSION, metadata_inner(meta)))
    con.execute("COMMIT;")
    (count,) = con.execute("SELECT COUNT(*) FROM messages").fetchone()
    con.close()
    if count != meta["messages"]:
        raise SystemExit(f"bag_import_ros2: .db3 has {count} rows, expected {meta['messages']}")


def bit_identical(a, b):
    """Whether every dataset of two HDF5 files has the same shape, dtype and bytes."""
    import h5py
    import numpy as np
    found = []
    with h5py.File(a) as f, h5py.File(b) as g:
        f.visititems(lambda name, o: found.append(name) if isinstance(o, h5py.Dataset) else None)
        same = all(name in g and f[name].dtype == g[name].dtype and np.array_equal(f[name][()], g[name][()])
                   for name in found)
        names_g = []
        g.visititems(lambda name, o: names_g.append(name) if isinstance(o, h5py.Dataset) else None)
    return same and sorted(found) == sorted(names_g), len(found)


def run(cmd):
    """Wall clock (perf_counter) and the child's CPU time (user + sys) of one command."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    s = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - s
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def uptime():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def stats(xs):
    return statistics.median(xs), min(xs), max(xs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--work", default=None, help="scratch directory (default: a new one in /tmp)")
    a = ap.parse_args()
    node = shutil.which("node")
    if node is None or not os.path.isdir(os.path.join(PREFIX, "node_modules", "@mcap", "core")):
        print(f"bag_import_ros2: skipped: needs node and the modules in {PREFIX} (tests/ros2/README.md)",
              file=sys.stderr)
        sys.exit(77)
    tec_bag = os.path.join(a.bin, "tec-bag")
    tec_diff = os.path.join(a.bin, "tec-diff")
    work = a.work or tempfile.mkdtemp(prefix="tec-bag-ros2-bench-", dir="/tmp")
    os.makedirs(work, exist_ok=True)
    bags = {
        "ros1 .bag": os.path.join(work, "run.bag"),
        "ros2 .mcap": os.path.join(work, "run_0.mcap"),
        "ros2 .db3": os.path.join(work, "run_0.db3"),
    }
    load_before = uptime()

    # --- the bags ------------------------------------------------------------------------
    conv = {}
    s = time.perf_counter()
    write_bag(bags["ros1 .bag"], a.seconds)
    conv["write ROS 1 bag (python3-rosbag)"] = time.perf_counter() - s
    dump_path = os.path.join(work, "dump.ndjson")
    s = time.perf_counter()
    n = dump(bags["ros1 .bag"], dump_path)
    conv["read + dump ROS 1 bag (python)"] = time.perf_counter() - s
    payloads, meta_path = os.path.join(work, "payloads.bin"), os.path.join(work, "meta.json")
    s = time.perf_counter()
    subprocess.run([node, os.path.join(HERE, "ros2_from_ros1.mjs"), dump_path, bags["ros2 .mcap"], payloads,
                    meta_path], check=True)
    conv["CDR + MCAP + read-back (node)"] = time.perf_counter() - s
    meta = json.load(open(meta_path))
    s = time.perf_counter()
    write_db3(payloads, meta, bags["ros2 .db3"])
    conv["write .db3 (python sqlite3)"] = time.perf_counter() - s
    if meta["messages"] != n:
        raise SystemExit(f"bag_import_ros2: converted {meta['messages']} of {n} messages")

    # --- correctness first ---------------------------------------------------------------
    logs = {k: os.path.join(work, f"check_{i}.h5") for i, k in enumerate(bags)}
    for k, b in bags.items():
        subprocess.run([tec_bag, "log", b, "-o", logs[k], "-q"], check=True)
    ref = logs["ros1 .bag"]
    for k in ["ros2 .mcap", "ros2 .db3"]:
        r = subprocess.run([tec_diff, logs[k], ref, "--ignore", "source"], capture_output=True, text=True)
        if r.returncode != 0:
            print(f"bag_import_ros2: FAIL: the log from {k} differs from the ROS 1 bag's "
                  f"(tec-diff exit {r.returncode}):\n{r.stdout}{r.stderr}", file=sys.stderr)
            sys.exit(1)
    exact = {k: bit_identical(logs[k], ref) for k in ["ros2 .mcap", "ros2 .db3"]}
    listings = {k: subprocess.run([tec_bag, "list", b], capture_output=True, text=True, check=True).stdout
                for k, b in bags.items()}

    # --- timing ----------------------------------------------------------------------------
    names = list(bags)
    wall = {(c, k): [] for c in ("log", "list") for k in names}
    cpu = {(c, k): [] for c in ("log", "list") for k in names}
    out_h5 = os.path.join(work, "out.h5")
    for r in range(a.repeats):
        order = names if r % 2 == 0 else names[::-1]
        for k in order:
            w, c = run([tec_bag, "log", bags[k], "-o", out_h5, "-q"])
            wall[("log", k)].append(w)
            cpu[("log", k)].append(c)
        for k in order:
            w, c = run([tec_bag, "list", bags[k]])
            wall[("list", k)].append(w)
            cpu[("list", k)].append(c)
    load_after = uptime()

    # --- report ------------------------------------------------------------------------------
    model = next((l.split(":", 1)[1].strip() for l in
                  subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines()
                  if l.startswith("Model name")), "?")
    print(f"tec-bag, ROS 2 vs ROS 1, same content: {n} messages ({a.seconds:g} s, 1 kHz joint states + "
          f"1 kHz wrench), {a.repeats} repeats, order alternated (forward/reverse) every repeat")
    print(f"CPU: {model}")
    print(f"load before: {load_before}")
    print(f"load after:  {load_after}")
    print(f"work dir: {work}")
    print()
    print("files:")
    for k, b in bags.items():
        print(f"  {k:<11} {os.path.getsize(b):>11,d} bytes  {os.path.getsize(b) / 1e6:6.1f} MB  {os.path.basename(b)}")
    print(f"  (MCAP: {meta['mcap_chunks']} zstd chunks of {meta['chunk_size'] // 1024} KiB, zstd level "
          f"{meta['zstd_level']}; CDR payload total {meta['cdr_bytes']:,d} bytes)")
    print()
    print("conversion:")
    for k, v in conv.items():
        print(f"  {k:<36} {v:7.1f} s")
    print(f"  {'total':<36} {sum(conv.values()):7.1f} s")
    print()
    print("correctness: tec-diff (--ignore source) of the ROS 2 logs against the ROS 1 log: identical (exit 0)")
    for k, (same, nd) in exact.items():
        print(f"  {k}: {nd} datasets, bit-identical to the ROS 1 log's: {'yes' if same else 'NO'}")
    print()
    for c in ("log", "list"):
        print(f"tec-bag {c}" + (" BAG -o out.h5 -q" if c == "log" else " BAG") +
              "   wall s (perf_counter)            child CPU s (user+sys)")
        print(f"  {'input':<11} {'median':>8} {'min':>8} {'max':>8}      {'median':>8} {'min':>8} {'max':>8}")
        for k in names:
            print(f"  {k:<11} " + " ".join(f"{x:8.3f}" for x in stats(wall[(c, k)])) + "      " +
                  " ".join(f"{x:8.3f}" for x in stats(cpu[(c, k)])))
        print(f"  ratio ROS2/ROS1 per repeat (wall)   median      min      max")
        for k in ["ros2 .mcap", "ros2 .db3"]:
            rr = [x / y for x, y in zip(wall[(c, k)], wall[(c, "ros1 .bag")])]
            print(f"    {k + ' / ros1':<31} " + " ".join(f"{x:8.2f}" for x in stats(rr)))
        print(f"  ratio ROS2/ROS1 per repeat (CPU)")
        for k in ["ros2 .mcap", "ros2 .db3"]:
            rr = [x / y for x, y in zip(cpu[(c, k)], cpu[(c, "ros1 .bag")])]
            print(f"    {k + ' / ros1':<31} " + " ".join(f"{x:8.2f}" for x in stats(rr)))
        print("  per repeat (wall s): " + "; ".join(
            f"{k}: " + " ".join(f"{x:.3f}" for x in wall[(c, k)]) for k in names))
        print()
    print("tec-bag list output:")
    for k in names:
        print(f"--- {k}")
        print(listings[k].rstrip())


if __name__ == "__main__":
    main()
