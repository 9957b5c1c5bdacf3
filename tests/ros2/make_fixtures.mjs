// Generates ROS 2 bag fixtures (MCAP + the payloads for the sqlite3 bag) with
// independent, widely used implementations:
//   MCAP container ........ @mcap/core (McapWriter / McapStreamReader / McapIndexedReader)
//   CDR encoding .......... @foxglove/rosmsg2-serialization (MessageWriter / MessageReader)
//                           from .msg text parsed by @foxglove/rosmsg ({ ros2: true })
//   zstd chunks ........... @foxglove/wasm-zstd (libzstd compiled to wasm)
//   lz4 chunks ............ lz4js (pure-JS LZ4 *frame* writer; @foxglove/wasm-lz4 only
//                           decompresses), cross-checked by decompressing with
//                           @foxglove/wasm-lz4 (the reference liblz4)
//
// Usage (see README.md):
//   node tests/ros2/make_fixtures.mjs [OUT_DIR] [PAYLOAD_JSON]
// Modules are loaded from $ROS2FIX_PREFIX/node_modules (default /tmp/ros2fix), so
// no node_modules directory lives in the repository.

import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { execFileSync } from "node:child_process";

import { fullText } from "./ros2_msgs.mjs";

const here = path.dirname(fileURLToPath(import.meta.url));
const PREFIX = process.env.ROS2FIX_PREFIX ?? "/tmp/ros2fix";
const require = createRequire(path.join(PREFIX, "node_modules", "_anchor.js"));

const mcap = require("@mcap/core");
const { parse: parseMsg } = require("@foxglove/rosmsg");
const { MessageWriter, MessageReader } = require("@foxglove/rosmsg2-serialization");
const zstd = require("@foxglove/wasm-zstd");
const lz4Decompress = require("@foxglove/wasm-lz4");
const lz4js = require("lz4js");

const OUT = path.resolve(process.argv[2] ?? path.join(here, "..", "..", "testdata", "ros2"));
const PAYLOAD_JSON = process.argv[3] ?? path.join(PREFIX, "payloads.json");

function pkgVersion(name) {
  const file = path.join(PREFIX, "node_modules", ...name.split("/"), "package.json");
  return JSON.parse(fs.readFileSync(file, "utf8")).version;
}
const VERSIONS = Object.fromEntries(
  ["@mcap/core", "@foxglove/rosmsg", "@foxglove/rosmsg2-serialization", "@foxglove/cdr",
    "@foxglove/wasm-zstd", "@foxglove/wasm-lz4", "lz4js"].map((n) => [n, pkgVersion(n)]),
);

// ---------------------------------------------------------------------------
// Content
// ---------------------------------------------------------------------------
const T0 = 1700000000123456789n;
const J = ["panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4", "panda_joint5",
  "panda_joint6", "panda_joint7"];
const ORDER = [3, 0, 6, 1, 5, 2, 4];
const Q0 = [0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4];
const q_of = (i, t) => Q0[i] + 0.05 * Math.sin(1.3 * t + i);
const dq_of = (i, t) => 0.05 * 1.3 * Math.cos(1.3 * t + i);
const w_of = (k, t) => 0.5 * (k + 1) + (k - 2.5) * t;

// The joint values must be bit-identical to what the C++ side computes with
// std::sin/std::cos (glibc).  V8's Math.sin/Math.cos (fdlibm port) differ by
// 1 ulp for some arguments, so take the doubles from the C library via python3
// (write_db3.py --libm-values) and report how many differ from Math.*.
const LIBM = JSON.parse(execFileSync(process.env.PYTHON ?? "python3",
  [path.join(here, "write_db3.py"), "--libm-values"], { encoding: "utf8" }));
const hexToF64 = (h) => Buffer.from(h, "hex").readDoubleLE(0);
let libmDiffers = 0;
function libmValue(kind, m, j, jsValue) {
  const v = hexToF64(LIBM[m][kind][j]);
  if (!Object.is(v, jsValue)) {
    const a = new BigInt64Array(new Float64Array([v]).buffer)[0];
    const b = new BigInt64Array(new Float64Array([jsValue]).buffer)[0];
    if (a - b > 1n || b - a > 1n) throw new Error(`libm and V8 differ by more than 1 ulp: ${kind} ${m} ${j}`);
    libmDiffers++;
  }
  return v;
}
const rosTime = (ns) => ({ sec: Number(ns / 1000000000n), nanosec: Number(ns % 1000000000n) });

function buildMessages() {
  const joint = [];
  for (let m = 0; m < 50; m++) {
    const stamp = T0 + BigInt(m) * 10000000n;
    const t = Number(stamp - T0) * 1e-9;
    joint.push({
      logTime: stamp + 1000000n,
      msg: {
        header: { stamp: rosTime(stamp), frame_id: "" },
        name: ["panda_finger_joint1", ...ORDER.map((j) => J[j]), "panda_finger_joint2"],
        position: Float64Array.from([0.04, ...ORDER.map((j, n) => libmValue("position", m, n, q_of(j, t))), 0.04]),
        velocity: Float64Array.from([0.0, ...ORDER.map((j, n) => libmValue("velocity", m, n, dq_of(j, t))), 0.0]),
        effort: new Float64Array(0),
      },
    });
  }
  const wrench = [];
  for (let m = 0; m < 50; m++) {
    const stamp = T0 + BigInt(m) * 10000000n;
    const t = Number(stamp - T0) * 1e-9;
    wrench.push({
      logTime: stamp,
      msg: {
        header: { stamp: rosTime(stamp), frame_id: "panda_link8" },
        wrench: {
          force: { x: w_of(0, t), y: w_of(1, t), z: w_of(2, t) },
          torque: { x: w_of(3, t), y: w_of(4, t), z: w_of(5, t) },
        },
      },
    });
  }
  const data = new Uint8Array(192);
  const dv = new DataView(data.buffer);
  for (let p = 0; p < 12; p++) {
    for (let k = 0; k < 3; k++) {
      if (p === 1 || p === 7) dv.setUint32(16 * p + 4 * k, 0x7fc00000, true);
      else dv.setFloat32(16 * p + 4 * k, Math.fround(0.001 * (k + 1) * p), true);
    }
    const r = (10 + p) & 255, g = (100 + p) & 255, b = (200 - p) & 255;
    dv.setUint32(16 * p + 12, ((r << 16) | (g << 8) | b) >>> 0, true);
  }
  const cloud = [{
    logTime: T0,
    msg: {
      header: { stamp: rosTime(T0), frame_id: "camera_depth_optical_frame" },
      height: 3,
      width: 4,
      fields: [
        { name: "x", offset: 0, datatype: 7, count: 1 },
        { name: "y", offset: 4, datatype: 7, count: 1 },
        { name: "z", offset: 8, datatype: 7, count: 1 },
        { name: "rgb", offset: 12, datatype: 7, count: 1 },
      ],
      is_bigendian: false,
      point_step: 16,
      row_step: 64,
      data,
      is_dense: false,
    },
  }];
  return [
    { topic: "/joint_states", type: "sensor_msgs/msg/JointState", msgs: joint },
    { topic: "/ft_sensor/wrench", type: "geometry_msgs/msg/WrenchStamped", msgs: wrench },
    { topic: "/camera/depth/points", type: "sensor_msgs/msg/PointCloud2", msgs: cloud },
  ];
}

const TOPICS = buildMessages();
for (const tp of TOPICS) {
  tp.schemaText = fullText(tp.type);
  tp.defs = parseMsg(tp.schemaText, { ros2: true });
  const writer = new MessageWriter(tp.defs);
  for (const m of tp.msgs) m.cdr = writer.writeMessage(m.msg);
}

// ---------------------------------------------------------------------------
// MCAP writing
// ---------------------------------------------------------------------------
class BufferWritable {
  #chunks = [];
  #size = 0n;
  position() { return this.#size; }
  async write(buf) { this.#chunks.push(Uint8Array.from(buf)); this.#size += BigInt(buf.byteLength); }
  bytes() { return Buffer.concat(this.#chunks); }
}

async function writeMcap(file, { useChunks, compression }) {
  const writable = new BufferWritable();
  let compressChunk;
  if (compression === "zstd") {
    compressChunk = (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) });
  } else if (compression === "lz4") {
    compressChunk = (d) => {
      const dst = new Uint8Array(lz4js.compressBound(d.byteLength) + 64);
      const n = lz4js.compressFrame(d, dst);
      return { compression: "lz4", compressedData: dst.subarray(0, n) };
    };
  }
  const w = new mcap.McapWriter({
    writable,
    useChunks,
    chunkSize: 8 * 1024, // several chunks, so chunk/message indexes are exercised
    compressChunk,
    startChannelId: 1,
  });
  await w.start({ profile: "ros2", library: `@mcap/core ${VERSIONS["@mcap/core"]} (tec tests/ros2/make_fixtures.mjs)` });
  for (const tp of TOPICS) {
    const schemaId = await w.registerSchema({
      name: tp.type,
      encoding: "ros2msg",
      data: new TextEncoder().encode(tp.schemaText),
    });
    tp.channelId = await w.registerChannel({
      topic: tp.topic,
      schemaId,
      messageEncoding: "cdr",
      metadata: new Map([["offered_qos_profiles", ""]]),
    });
  }
  for (const tp of TOPICS) {
    let seq = 0;
    for (const m of tp.msgs) {
      await w.addMessage({
        channelId: tp.channelId,
        sequence: seq++,
        logTime: m.logTime,
        publishTime: m.logTime,
        data: m.cdr,
      });
    }
  }
  await w.end();
  const bytes = writable.bytes();
  fs.mkdirSync(path.dirname(file), { recursive: true });
  fs.writeFileSync(file, bytes);
  return bytes;
}

// ---------------------------------------------------------------------------
// metadata.yaml (rosbag2 Jazzy, metadata version 8)
// ---------------------------------------------------------------------------
const ALL = TOPICS.flatMap((tp) => tp.msgs.map((m) => m.logTime));
const START = ALL.reduce((a, b) => (b < a ? b : a));
const END = ALL.reduce((a, b) => (b > a ? b : a));
const COUNT = ALL.length;

function metadataYaml(storageId, relFile) {
  const topics = TOPICS.map((tp) => `    - topic_metadata:
        name: ${tp.topic}
        type: ${tp.type}
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: ${tp.msgs.length}`).join("\n");
  return `rosbag2_bagfile_information:
  version: 8
  storage_identifier: ${storageId}
  duration:
    nanoseconds: ${END - START}
  starting_time:
    nanoseconds_since_epoch: ${START}
  message_count: ${COUNT}
  topics_with_message_count:
${topics}
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - ${relFile}
  files:
    - path: ${relFile}
      starting_time:
        nanoseconds_since_epoch: ${START}
      duration:
        nanoseconds: ${END - START}
      message_count: ${COUNT}
  custom_data: ~
  ros_distro: jazzy
`;
}

// ---------------------------------------------------------------------------
// Verification
// ---------------------------------------------------------------------------
function assert(cond, what) { if (!cond) throw new Error(`verification failed: ${what}`); }
function sameBytes(a, b) { return Buffer.compare(Buffer.from(a), Buffer.from(b)) === 0; }
const decompressHandlers = {
  zstd: (buf, size) => zstd.decompress(buf, Number(size)),
  lz4: (buf, size) => lz4Decompress(buf, Number(size)),
};

function checkDecoded(tp, idx, dec) {
  const exp = tp.msgs[idx].msg;
  const where = `${tp.topic}[${idx}]`;
  const st = dec.header.stamp;
  const ns = BigInt(st.sec) * 1000000000n + BigInt(st.nanosec);
  assert(ns === BigInt(exp.header.stamp.sec) * 1000000000n + BigInt(exp.header.stamp.nanosec), `${where} stamp`);
  if (tp.topic === "/joint_states") {
    assert(ns === T0 + BigInt(idx) * 10000000n, `${where} stamp value`);
  }
  assert(dec.header.frame_id === exp.header.frame_id, `${where} frame_id`);
  const eqArr = (a, b) => a.length === b.length && [...a].every((v, i) => Object.is(v, b[i]));
  if (tp.topic === "/joint_states") {
    assert(eqArr(dec.name, exp.name), `${where} name`);
    assert(eqArr(dec.position, exp.position), `${where} position`);
    assert(eqArr(dec.velocity, exp.velocity), `${where} velocity`);
    assert(dec.effort.length === 0, `${where} effort`);
  } else if (tp.topic === "/ft_sensor/wrench") {
    for (const part of ["force", "torque"]) {
      for (const c of ["x", "y", "z"]) {
        assert(Object.is(dec.wrench[part][c], exp.wrench[part][c]), `${where} ${part}.${c}`);
      }
    }
  } else {
    for (const k of ["height", "width", "is_bigendian", "point_step", "row_step", "is_dense"]) {
      assert(dec[k] === exp[k], `${where} ${k}`);
    }
    assert(dec.fields.length === 4, `${where} fields`);
    dec.fields.forEach((f, i) => {
      const e = exp.fields[i];
      assert(f.name === e.name && f.offset === e.offset && f.datatype === e.datatype && f.count === e.count,
        `${where} field ${i}`);
    });
    assert(sameBytes(dec.data, exp.data), `${where} data bytes`);
    const dv = new DataView(dec.data.buffer, dec.data.byteOffset, dec.data.byteLength);
    assert(dv.getUint32(16, true) === 0x7fc00000 && Number.isNaN(dv.getFloat32(16 + 4, true)), `${where} NaN`);
    assert(dv.getFloat32(16 * 2, true) === Math.fround(0.002), `${where} point 2 x`);
    assert(dv.getUint32(12, true) === ((10 << 16) | (100 << 8) | 200), `${where} rgb 0`);
  }
}

async function verifyMcap(file, { indexed, expectCompression, expectChunks }) {
  const bytes = fs.readFileSync(file);
  const byChannel = new Map(TOPICS.map((tp) => [tp.channelId, tp]));
  const readers = new Map(TOPICS.map((tp) => [tp.channelId, new MessageReader(tp.defs)]));

  // 1. stream reader: every record in file order
  const sr = new mcap.McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
  sr.append(bytes);
  const counts = new Map();
  const kinds = new Map();
  let header, statistics;
  const fileOrder = [];
  for (let rec; (rec = sr.nextRecord());) {
    kinds.set(rec.type, (kinds.get(rec.type) ?? 0) + 1);
    if (rec.type === "Header") header = rec;
    if (rec.type === "Statistics") statistics = rec;
    if (rec.type === "Chunk") assert(rec.compression === expectCompression, `${file} chunk compression ${rec.compression}`);
    if (rec.type === "Schema") {
      const tp = TOPICS.find((t) => t.type === rec.name);
      assert(tp && rec.encoding === "ros2msg" && new TextDecoder().decode(rec.data) === tp.schemaText, `${file} schema`);
    }
    if (rec.type === "Channel") {
      const tp = byChannel.get(rec.id);
      assert(tp && tp.topic === rec.topic && rec.messageEncoding === "cdr", `${file} channel`);
    }
    if (rec.type === "Message") {
      const tp = byChannel.get(rec.channelId);
      const idx = counts.get(tp) ?? 0;
      counts.set(tp, idx + 1);
      assert(rec.logTime === tp.msgs[idx].logTime && rec.publishTime === tp.msgs[idx].logTime, `${file} log_time`);
      assert(sameBytes(rec.data, tp.msgs[idx].cdr), `${file} bytes ${tp.topic}[${idx}]`);
      checkDecoded(tp, idx, readers.get(rec.channelId).readMessage(rec.data));
      fileOrder.push(`${tp.topic}#${idx}`);
    }
  }
  assert(sr.done(), `${file} stream reader reached the footer`);
  assert(header.profile === "ros2", `${file} profile`);
  for (const tp of TOPICS) assert(counts.get(tp) === tp.msgs.length, `${file} count ${tp.topic}`);
  assert(fileOrder.length === COUNT, `${file} total`);
  assert(statistics && statistics.messageCount === BigInt(COUNT)
    && statistics.messageStartTime === START && statistics.messageEndTime === END, `${file} statistics`);
  assert(((kinds.get("Chunk") ?? 0) > 0) === expectChunks, `${file} chunking`);

  // 2. indexed reader (uses chunk indexes + message indexes; yields in log_time order)
  if (indexed) {
    const readable = {
      size: async () => BigInt(bytes.byteLength),
      read: async (off, size) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(off), Number(size)),
    };
    const ir = await mcap.McapIndexedReader.Initialize({ readable, decompressHandlers });
    assert(ir.chunkIndexes.length === kinds.get("Chunk"), `${file} chunk index count`);
    let n = 0, last = -1n;
    const seen = new Map();
    for await (const rec of ir.readMessages()) {
      const tp = byChannel.get(rec.channelId);
      const idx = tp.msgs.findIndex((m) => m.logTime === rec.logTime);
      assert(idx >= 0 && sameBytes(rec.data, tp.msgs[idx].cdr), `${file} indexed bytes`);
      checkDecoded(tp, idx, readers.get(rec.channelId).readMessage(rec.data));
      assert(rec.logTime >= last, `${file} indexed order`);
      last = rec.logTime;
      seen.set(tp, (seen.get(tp) ?? 0) + 1);
      n++;
    }
    assert(n === COUNT, `${file} indexed total`);
  }
  return Object.fromEntries(kinds);
}

// ---------------------------------------------------------------------------
// main
// ---------------------------------------------------------------------------
await zstd.isLoaded;
await lz4Decompress.isLoaded;

const files = {
  zstd: path.join(OUT, "spec_mcap", "spec_mcap_0.mcap"),
  lz4: path.join(OUT, "spec_lz4.mcap"),
  plain: path.join(OUT, "spec_plain.mcap"),
};
await writeMcap(files.zstd, { useChunks: true, compression: "zstd" });
await writeMcap(files.lz4, { useChunks: true, compression: "lz4" });
await writeMcap(files.plain, { useChunks: false, compression: "" });
fs.writeFileSync(path.join(OUT, "spec_mcap", "metadata.yaml"), metadataYaml("mcap", "spec_mcap_0.mcap"));
fs.mkdirSync(path.join(OUT, "spec_db3"), { recursive: true });
fs.writeFileSync(path.join(OUT, "spec_db3", "metadata.yaml"), metadataYaml("sqlite3", "spec_db3_0.db3"));

const expected = {
  generated_by: "tests/ros2/make_fixtures.mjs + tests/ros2/write_db3.py",
  libraries: VERSIONS,
  message_count: COUNT,
  starting_time_ns: String(START),
  end_time_ns: String(END),
  duration_ns: String(END - START),
  topics: TOPICS.map((tp) => ({
    name: tp.topic,
    type: tp.type,
    message_count: tp.msgs.length,
    first_log_time_ns: String(tp.msgs[0].logTime),
    last_log_time_ns: String(tp.msgs[tp.msgs.length - 1].logTime),
    first_cdr_sizes: tp.msgs.slice(0, 2).map((m) => m.cdr.byteLength),
  })),
};
fs.writeFileSync(path.join(OUT, "expected.json"), JSON.stringify(expected, null, 2) + "\n");

// payloads for write_db3.py (not committed)
fs.writeFileSync(PAYLOAD_JSON, JSON.stringify({
  ros_distro: "jazzy",
  metadata_yaml: metadataYaml("sqlite3", "spec_db3_0.db3"),
  topics: TOPICS.map((tp) => ({
    name: tp.topic,
    type: tp.type,
    messages: tp.msgs.map((m) => ({ timestamp: String(m.logTime), data: Buffer.from(m.cdr).toString("hex") })),
  })),
}));

// The lz4 frames written by lz4js must be readable by the reference liblz4 (wasm-lz4);
// verifyMcap decompresses every lz4 chunk with it.
const k1 = await verifyMcap(files.zstd, { indexed: true, expectCompression: "zstd", expectChunks: true });
const k2 = await verifyMcap(files.lz4, { indexed: true, expectCompression: "lz4", expectChunks: true });
const k3 = await verifyMcap(files.plain, { indexed: false, expectCompression: "", expectChunks: false });
console.log("records zstd :", JSON.stringify(k1));
console.log("records lz4  :", JSON.stringify(k2));
console.log("records plain:", JSON.stringify(k3));
for (const f of Object.values(files)) console.log(`${path.relative(OUT, f)}: ${fs.statSync(f).size} bytes`);
console.log(`payloads -> ${PAYLOAD_JSON}`);
console.log("libraries:", JSON.stringify(VERSIONS));
console.log(`joint values taken from libm that differ from V8 Math.sin/cos by 1 ulp: ${libmDiffers}`);
console.log("mcap verification OK");
