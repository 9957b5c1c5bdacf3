// Converts a ROS 1 bag, dumped message by message by bench/bag_import_ros2.py, into
//   (a) a rosbag2-style MCAP file: profile ros2, ros2msg schemas, CDR messages, zstd chunks of
//       768 KiB (rosbag2_storage_mcap's default chunk size), with message/chunk indexes,
//       statistics and summary offsets;
//   (b) the CDR payloads (topic id, timestamp, bytes) from which the python driver builds the
//       rosbag2 sqlite3 .db3 (node 20 has no sqlite).
// Same topics, same header stamps; log/publish time (MCAP) and timestamp (.db3) = the ROS 1
// bag's receive time.
//
//   node bench/ros2_from_ros1.mjs DUMP.ndjson OUT.mcap PAYLOADS.bin META.json
//
// DUMP.ndjson: first line {"topics":[{"topic","type"}...]} (ROS 1 types, pkg/Name), then one
// line per message [topic index, "receive time ns", message as JSON (header.seq dropped,
// times as {sec, nanosec})].
// PAYLOADS.bin: per message u16 topic id (1-based, in the order of "topics"), i64 timestamp,
// u32 length, CDR bytes (all little endian).
// Modules come from $ROS2FIX_PREFIX/node_modules (default /tmp/ros2fix), like
// tests/ros2/make_fixtures.mjs, whose approach (and .msg texts) this follows.

import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

import { fullText } from "../tests/ros2/ros2_msgs.mjs";

const PREFIX = process.env.ROS2FIX_PREFIX ?? "/tmp/ros2fix";
const require = createRequire(path.join(PREFIX, "node_modules", "_anchor.js"));
const mcap = require("@mcap/core");
const { parse: parseMsg } = require("@foxglove/rosmsg");
const { MessageWriter } = require("@foxglove/rosmsg2-serialization");
const zstd = require("@foxglove/wasm-zstd");

const [DUMP, OUT_MCAP, OUT_BIN, OUT_META] = process.argv.slice(2);
if (!OUT_META) {
  console.error("usage: node bench/ros2_from_ros1.mjs DUMP.ndjson OUT.mcap PAYLOADS.bin META.json");
  process.exit(64);
}
const CHUNK_SIZE = 768 * 1024;  // rosbag2_storage_mcap default
const ZSTD_LEVEL = 1;           // mcap C++ CompressionLevel::Default for zstd, rosbag2's default

const VERSION = JSON.parse(fs.readFileSync(path.join(PREFIX, "node_modules", "@mcap", "core", "package.json"), "utf8")).version;

class FileWritable {  // IWritable on a file descriptor, buffered
  #fd; #pos = 0n; #buf = []; #bufBytes = 0;
  constructor(file) { this.#fd = fs.openSync(file, "w"); }
  position() { return this.#pos; }
  async write(b) {
    this.#buf.push(Buffer.from(b));  // copy: the writer may reuse its buffer
    this.#bufBytes += b.byteLength;
    this.#pos += BigInt(b.byteLength);
    if (this.#bufBytes > 4 << 20) this.flush();
  }
  flush() {
    if (this.#bufBytes) fs.writeSync(this.#fd, Buffer.concat(this.#buf));
    this.#buf = []; this.#bufBytes = 0;
  }
  close() { this.flush(); fs.closeSync(this.#fd); }
}

const t0 = performance.now();
await zstd.isLoaded;
const lines = fs.readFileSync(DUMP, "utf8").split("\n");
const head = JSON.parse(lines[0]);
const topics = head.topics.map((t) => {
  const [pkg, name] = t.type.split("/");
  const schemaText = fullText(t.type);
  return {
    topic: t.topic,
    type: `${pkg}/msg/${name}`,
    schemaText,
    writer: new MessageWriter(parseMsg(schemaText, { ros2: true })),
    count: 0,
    seq: 0,
    first: null,
    last: null,
  };
});

const writable = new FileWritable(OUT_MCAP);
const w = new mcap.McapWriter({
  writable,
  useChunks: true,
  chunkSize: CHUNK_SIZE,
  compressChunk: (d) => ({ compression: "zstd", compressedData: zstd.compress(d, ZSTD_LEVEL) }),
});
await w.start({ profile: "ros2", library: `@mcap/core ${VERSION} (tec bench/ros2_from_ros1.mjs)` });
for (const tp of topics) {
  const schemaId = await w.registerSchema({ name: tp.type, encoding: "ros2msg", data: new TextEncoder().encode(tp.schemaText) });
  tp.channelId = await w.registerChannel({
    topic: tp.topic, schemaId, messageEncoding: "cdr", metadata: new Map([["offered_qos_profiles", ""]]),
  });
}

const binFd = fs.openSync(OUT_BIN, "w");
let bin = [], binBytes = 0;
const flushBin = () => { if (binBytes) fs.writeSync(binFd, Buffer.concat(bin)); bin = []; binBytes = 0; };

let n = 0, cdrBytes = 0, minT = null, maxT = null;
for (let i = 1; i < lines.length; i++) {
  if (lines[i] === "") continue;
  const [ti, recv, msg] = JSON.parse(lines[i]);
  const tp = topics[ti];
  const t = BigInt(recv);
  const cdr = tp.writer.writeMessage(msg);
  await w.addMessage({ channelId: tp.channelId, sequence: tp.seq++, logTime: t, publishTime: t, data: cdr });
  const rec = Buffer.allocUnsafe(14 + cdr.byteLength);
  rec.writeUInt16LE(ti + 1, 0);
  rec.writeBigInt64LE(t, 2);
  rec.writeUInt32LE(cdr.byteLength, 10);
  rec.set(cdr, 14);
  bin.push(rec); binBytes += rec.byteLength;
  if (binBytes > 4 << 20) flushBin();
  tp.count++;
  if (tp.first === null) tp.first = t;
  tp.last = t;
  if (minT === null || t < minT) minT = t;
  if (maxT === null || t > maxT) maxT = t;
  cdrBytes += cdr.byteLength;
  n++;
}
await w.end();
writable.close();
flushBin();
fs.closeSync(binFd);

// Read the MCAP back through its indexes: every message, in log-time order, counts per channel.
const bytes = fs.readFileSync(OUT_MCAP);
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (off, size) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(off), Number(size)),
};
const ir = await mcap.McapIndexedReader.Initialize({
  readable,
  decompressHandlers: { zstd: (buf, size) => zstd.decompress(buf, Number(size)) },
});
let back = 0, last = -1n;
for await (const rec of ir.readMessages()) {
  if (rec.logTime < last) throw new Error("MCAP read back out of log-time order");
  last = rec.logTime;
  back++;
}
if (back !== n) throw new Error(`MCAP read back ${back} messages, wrote ${n}`);
const chunks = ir.chunkIndexes.length;

fs.writeFileSync(OUT_META, JSON.stringify({
  messages: n,
  cdr_bytes: cdrBytes,
  mcap_chunks: chunks,
  chunk_size: CHUNK_SIZE,
  zstd_level: ZSTD_LEVEL,
  start_ns: String(minT),
  end_ns: String(maxT),
  topics: topics.map((tp) => ({
    topic: tp.topic, type: tp.type, count: tp.count, first_ns: String(tp.first), last_ns: String(tp.last),
  })),
  seconds: (performance.now() - t0) / 1000,
}, null, 1) + "\n");
console.error(`ros2_from_ros1: ${n} messages, ${chunks} zstd chunks, ${(bytes.byteLength / 1e6).toFixed(1)} MB mcap, ` +
  `${((performance.now() - t0) / 1000).toFixed(1)} s`);
