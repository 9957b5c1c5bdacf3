#!/usr/bin/env python3
"""Build testdata/ros2/spec_db3/spec_db3_0.db3 (rosbag2 sqlite3 storage, Jazzy
schema version 3) from the CDR payloads that make_fixtures.mjs produced, then
verify it.

Usage: python3 tests/ros2/write_db3.py [PAYLOAD_JSON] [OUT_DIR]
  PAYLOAD_JSON defaults to /tmp/ros2fix/payloads.json
  OUT_DIR      defaults to testdata/ros2 (next to this repository's tests/)

       python3 tests/ros2/write_db3.py --libm-values
  prints (JSON, hex of IEEE-754 doubles) the joint positions/velocities computed
  with the C library's sin/cos.  make_fixtures.mjs calls this so that the
  fixtures carry exactly the doubles a C++ program on this system computes
  (V8's Math.sin/Math.cos differ from glibc by 1 ulp for a few arguments).

Only the standard library is used (sqlite3, struct, math).  Besides the
database, the script checks:
  * every blob equals the corresponding Message record of spec_plain.mcap
    (parsed here with a minimal, independent MCAP record walker);
  * the JointState / WrenchStamped CDR payloads decode (by a small hand-written
    CDR reader) to exactly the doubles that this machine's C libm produces for
    the formulas, i.e. what a C++ test computing the same expressions gets.
"""
import json
import math
import os
import sqlite3
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ARGS = [a for a in sys.argv[1:] if a != "--libm-values"]
PAYLOADS = ARGS[0] if len(ARGS) > 0 else "/tmp/ros2fix/payloads.json"
OUT = ARGS[1] if len(ARGS) > 1 else os.path.join(HERE, "..", "..", "testdata", "ros2")
OUT = os.path.abspath(OUT)

# Statements as rosbag2_storage_sqlite3 (Jazzy, kDBSchemaVersion_ = 3) issues them.
CREATE = [
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);",
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
    "metadata TEXT NOT NULL);",
    "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
    "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,"
    "type_description_hash TEXT NOT NULL);",
    "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
    "timestamp INTEGER NOT NULL, data BLOB NOT NULL);",
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC);",
]
SCHEMA_VERSION = 3
METADATA_VERSION = 8


def build(payload, db_path):
    if os.path.exists(db_path):
        os.remove(db_path)
    con = sqlite3.connect(db_path, isolation_level=None)  # autocommit; explicit BEGIN below
    con.execute("PRAGMA journal_mode=DELETE;")
    # rosbag2 uses the default 4096-byte pages; 1024 keeps the fixture under 50 KB.
    con.execute("PRAGMA page_size=1024;")
    con.execute("BEGIN;")
    for stmt in CREATE:
        con.execute(stmt)
    con.execute("INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)",
                (SCHEMA_VERSION, payload["ros_distro"]))
    for t in payload["topics"]:
        con.execute(
            "INSERT INTO topics(name, type, serialization_format, offered_qos_profiles, "
            "type_description_hash) VALUES (?, ?, ?, ?, ?)",
            (t["name"], t["type"], "cdr", "", ""))
    topic_ids = {name: i for i, name in con.execute("SELECT id, name FROM topics ORDER BY id")}
    for t in payload["topics"]:
        tid = topic_ids[t["name"]]
        for m in t["messages"]:
            con.execute("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);",
                        (int(m["timestamp"]), tid, bytes.fromhex(m["data"])))
    # rosbag2 stores YAML::Dump of the BagMetadata node (no top-level wrapper key).
    yaml_lines = payload["metadata_yaml"].splitlines()
    assert yaml_lines[0] == "rosbag2_bagfile_information:"
    inner = "\n".join(line[2:] for line in yaml_lines[1:])
    con.execute("INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)",
                (METADATA_VERSION, inner))
    con.execute("COMMIT;")
    con.execute("VACUUM;")
    con.close()


def mcap_messages(path):
    """Minimal walker for an unchunked MCAP file: yields (channel_id, log_time, data)."""
    b = open(path, "rb").read()
    magic = b"\x89MCAP0\r\n"
    assert b[:8] == magic and b[-8:] == magic, "not an MCAP file"
    pos = 8
    topics = {}
    while pos < len(b) - 8:
        op = b[pos]
        (length,) = struct.unpack_from("<Q", b, pos + 1)
        body = b[pos + 9: pos + 9 + length]
        pos += 9 + length
        if op == 0x04:  # Channel
            cid, _sid, tlen = struct.unpack_from("<HHI", body, 0)
            topics[cid] = body[8:8 + tlen].decode()
        elif op == 0x05:  # Message
            cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", body, 0)
            yield topics[cid], log_time, body[22:]
        elif op == 0x06:  # Chunk
            raise AssertionError("spec_plain.mcap is expected to be unchunked")
        elif op == 0x0F:  # DataEnd
            break


class Cdr:
    def __init__(self, data):
        assert data[:4] == b"\x00\x01\x00\x00", "expected CDR_LE encapsulation"
        self.b = data[4:]
        self.p = 0

    def align(self, n):
        self.p += (-self.p) % n

    def u32(self):
        self.align(4)
        (v,) = struct.unpack_from("<I", self.b, self.p)
        self.p += 4
        return v

    def i32(self):
        self.align(4)
        (v,) = struct.unpack_from("<i", self.b, self.p)
        self.p += 4
        return v

    def f64(self):
        self.align(8)
        (v,) = struct.unpack_from("<d", self.b, self.p)
        self.p += 8
        return v

    def string(self):
        n = self.u32()
        s = self.b[self.p:self.p + n]
        self.p += n
        assert s[-1:] == b"\x00"
        return s[:-1].decode()

    def header(self):
        sec = self.i32()
        nsec = self.u32()
        return sec * 1000000000 + nsec, self.string()


T0 = 1700000000123456789
J = ["panda_joint%d" % (i + 1) for i in range(7)]
ORDER = [3, 0, 6, 1, 5, 2, 4]
Q0 = [0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4]


def q_of(i, t):
    return Q0[i] + 0.05 * math.sin(1.3 * t + i)


def dq_of(i, t):
    return 0.05 * 1.3 * math.cos(1.3 * t + i)


def w_of(k, t):
    return 0.5 * (k + 1) + (k - 2.5) * t


def check_values(topic, idx, data, problems):
    c = Cdr(data)
    stamp, frame = c.header()
    exp_stamp = T0 + idx * 10000000 if topic != "/camera/depth/points" else T0
    t = 1e-9 * float(stamp - T0)
    if stamp != exp_stamp:
        problems.append("%s[%d] stamp %d" % (topic, idx, stamp))
    if topic == "/joint_states":
        names = [c.string() for _ in range(c.u32())]
        pos = [c.f64() for _ in range(c.u32())]
        vel = [c.f64() for _ in range(c.u32())]
        eff = [c.f64() for _ in range(c.u32())]
        exp_names = ["panda_finger_joint1"] + [J[j] for j in ORDER] + ["panda_finger_joint2"]
        exp_pos = [0.04] + [q_of(j, t) for j in ORDER] + [0.04]
        exp_vel = [0.0] + [dq_of(j, t) for j in ORDER] + [0.0]
        if frame != "" or names != exp_names or eff != []:
            problems.append("%s[%d] names/frame/effort" % (topic, idx))
        for what, got, exp in (("position", pos, exp_pos), ("velocity", vel, exp_vel)):
            for i, (g, e) in enumerate(zip(got, exp)):
                if struct.pack("<d", g) != struct.pack("<d", e):
                    problems.append("%s[%d] %s[%d]: cdr %r != libm %r" % (topic, idx, what, i, g, e))
            if len(got) != len(exp):
                problems.append("%s[%d] %s length" % (topic, idx, what))
    elif topic == "/ft_sensor/wrench":
        vals = [c.f64() for _ in range(6)]
        exp = [w_of(k, t) for k in range(6)]
        if frame != "panda_link8":
            problems.append("%s[%d] frame" % (topic, idx))
        for k, (g, e) in enumerate(zip(vals, exp)):
            if struct.pack("<d", g) != struct.pack("<d", e):
                problems.append("%s[%d] w[%d]: cdr %r != %r" % (topic, idx, k, g, e))
    if c.p != len(c.b):
        if topic != "/camera/depth/points":
            problems.append("%s[%d] trailing bytes" % (topic, idx))


def verify(payload, db_path, plain_mcap):
    con = sqlite3.connect("file:%s?mode=ro" % db_path, uri=True)
    problems = []
    (jm,) = con.execute("PRAGMA journal_mode").fetchone()
    assert jm == "delete", jm
    assert con.execute("SELECT schema_version, ros_distro FROM schema").fetchall() == \
        [(SCHEMA_VERSION, payload["ros_distro"])]
    topics = con.execute("SELECT id, name, type, serialization_format FROM topics ORDER BY id").fetchall()
    assert topics == [(i + 1, t["name"], t["type"], "cdr") for i, t in enumerate(payload["topics"])], topics
    rows = con.execute(
        "SELECT messages.id, topics.name, timestamp, data FROM messages "
        "JOIN topics ON messages.topic_id = topics.id ORDER BY messages.id").fetchall()
    flat = [(t["name"], int(m["timestamp"]), bytes.fromhex(m["data"]))
            for t in payload["topics"] for m in t["messages"]]
    assert [(r[1], r[2], bytes(r[3])) for r in rows] == flat, "db rows differ from payloads"
    mc = list(mcap_messages(plain_mcap))
    assert len(mc) == len(rows), (len(mc), len(rows))
    for (rid, name, ts, data), (mtopic, mts, mdata) in zip(rows, mc):
        assert (name, ts, bytes(data)) == (mtopic, mts, mdata), "db row %d != mcap message" % rid
    counts = {}
    for _rid, name, _ts, data in rows:
        idx = counts.get(name, 0)
        counts[name] = idx + 1
        check_values(name, idx, bytes(data), problems)
    ((md_version, md_text),) = con.execute("SELECT metadata_version, metadata FROM metadata").fetchall()
    assert md_version == METADATA_VERSION and "storage_identifier: sqlite3" in md_text
    con.close()
    return counts, problems


def libm_values():
    out = []
    for m in range(50):
        t = 1e-9 * float(m * 10000000)
        out.append({
            "position": [struct.pack("<d", q_of(j, t)).hex() for j in ORDER],
            "velocity": [struct.pack("<d", dq_of(j, t)).hex() for j in ORDER],
        })
    json.dump(out, sys.stdout)


def main():
    payload = json.load(open(PAYLOADS))
    db_dir = os.path.join(OUT, "spec_db3")
    os.makedirs(db_dir, exist_ok=True)
    db_path = os.path.join(db_dir, "spec_db3_0.db3")
    build(payload, db_path)
    counts, problems = verify(payload, db_path, os.path.join(OUT, "spec_plain.mcap"))
    print("sqlite %s" % sqlite3.sqlite_version)
    print("%s: %d bytes" % (os.path.relpath(db_path, OUT), os.path.getsize(db_path)))
    print("rows per topic:", counts)
    if problems:
        print("VALUE MISMATCHES (%d):" % len(problems))
        for p in problems[:50]:
            print("  " + p)
        sys.exit(1)
    print("db3 verification OK (blobs == spec_plain.mcap messages; values == libm)")


if __name__ == "__main__":
    if sys.argv[1:] == ["--libm-values"]:
        libm_values()
    else:
        main()
