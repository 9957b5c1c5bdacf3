// Reads a plan that tec-bag export wrote as MCAP with independent libraries and compares it with
// the plan's CSV (tec-track plan --csv): @mcap/core's stream reader (every CRC checked) and
// indexed reader (through the summary's chunk and message indexes), the schemas parsed by
// @foxglove/rosmsg and each message decoded by @foxglove/rosmsg2-serialization.
// Usage: node read_plan.mjs PLAN.mcap PLAN.csv   (modules from $ROS2FIX_PREFIX, default /tmp/ros2fix)
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

const PREFIX = process.env.ROS2FIX_PREFIX ?? "/tmp/ros2fix";
const require = createRequire(path.join(PREFIX, "node_modules", "_anchor.js"));
const mcap = require("@mcap/core");
const { parse: parseMsg } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

const [file, csvFile] = process.argv.slice(2);
const fail = (what) => {
  console.error(`read_plan.mjs: ${file}: ${what}`);
  process.exit(1);
};
const assert = (ok, what) => ok || fail(what);

// The CSV: t, q1..qn, dq1..dqn, x, y, z, qx, qy, qz, qw, segment.
const lines = fs.readFileSync(csvFile, "utf8").trim().split("\n");
const head = lines[0].split(",");
const n = head.filter((h) => /^q\d+$/.test(h)).length;
const rows = lines.slice(1).map((l) => l.split(",").map(Number));

function check(topicType, msg) {
  if (topicType === "trajectory_msgs/msg/JointTrajectory") {
    assert(msg.joint_names.length === n, `${msg.joint_names.length} joint names for ${n} joints`);
    assert(msg.points.length === rows.length, `${msg.points.length} points, the CSV ${rows.length} rows`);
    msg.points.forEach((p, k) => {
      const r = rows[k];
      for (let j = 0; j < n; j++) {
        assert(p.positions[j] === r[1 + j], `point ${k} position ${j}: ${p.positions[j]} against ${r[1 + j]}`);
        assert(p.velocities[j] === r[1 + n + j], `point ${k} velocity ${j}`);
      }
      const ns = BigInt(p.time_from_start.sec) * 1000000000n + BigInt(p.time_from_start.nanosec);
      assert(ns === BigInt(Math.round(r[0] * 1e9)), `point ${k} time_from_start ${ns} ns against ${r[0]} s`);
    });
    return "trajectory";
  }
  if (topicType === "nav_msgs/msg/Path") {
    assert(msg.poses.length === rows.length, `${msg.poses.length} poses, the CSV ${rows.length} rows`);
    assert(msg.header.frame_id.length > 0, "the path names no frame");
    msg.poses.forEach((p, k) => {
      const r = rows[k];
      const got = [p.pose.position.x, p.pose.position.y, p.pose.position.z, p.pose.orientation.x, p.pose.orientation.y,
        p.pose.orientation.z, p.pose.orientation.w];
      got.forEach((v, j) => assert(v === r[1 + 2 * n + j], `pose ${k} value ${j}: ${v} against ${r[1 + 2 * n + j]}`));
      assert(p.header.frame_id === msg.header.frame_id, `pose ${k} frame`);
    });
    return "path";
  }
  fail(`unexpected type ${topicType}`);
}

const bytes = fs.readFileSync(file);
const schemas = new Map(), channels = new Map(), readers = new Map();
const readerOf = (channelId) => {
  if (!readers.has(channelId)) {
    const ch = channels.get(channelId);
    const sc = schemas.get(ch.schemaId);
    assert(sc.encoding === "ros2msg" && ch.messageEncoding === "cdr", "schema encoding or message encoding");
    readers.set(channelId, { type: sc.name, reader: new MessageReader(parseMsg(new TextDecoder().decode(sc.data), { ros2: true })) });
  }
  return readers.get(channelId);
};

// 1. Every record in file order, CRCs validated.
const sr = new mcap.McapStreamReader({ includeChunks: true, validateCrcs: true });
sr.append(bytes);
const seen = [];
let statistics;
for (let rec; (rec = sr.nextRecord());) {
  if (rec.type === "Header") assert(rec.profile === "ros2", `profile ${rec.profile}`);
  if (rec.type === "Schema") schemas.set(rec.id, rec);
  if (rec.type === "Channel") channels.set(rec.id, rec);
  if (rec.type === "Statistics") statistics = rec;
  if (rec.type === "Message") {
    const { type, reader } = readerOf(rec.channelId);
    seen.push(check(type, reader.readMessage(rec.data)));
  }
}
assert(sr.done(), "the stream reader did not reach the footer");
assert(seen.sort().join() === "path,trajectory", `messages ${seen.join()}`);
assert(statistics && statistics.messageCount === 2n && statistics.chunkCount >= 1, "statistics");

// 2. Through the summary's indexes, as an indexed reader (or rosbag2's MCAP storage) does.
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (off, size) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(off), Number(size)),
};
const ir = await mcap.McapIndexedReader.Initialize({ readable });
let indexed = 0;
for await (const rec of ir.readMessages()) {
  const { type, reader } = readerOf(rec.channelId);
  check(type, reader.readMessage(rec.data));
  indexed++;
}
assert(indexed === 2, `the indexed reader found ${indexed} messages`);
console.log(`read_plan.mjs: ${file}: ${rows.length} points and poses as in the CSV (stream and indexed readers)`);
