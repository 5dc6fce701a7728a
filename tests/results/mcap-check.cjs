// mcap-check.cjs FILE EXPECT.json: read an MCAP file with the MCAP project's own reader
// (@mcap/core) and check it: every record by the streaming reader with CRCs checked, the data
// section's CRC recomputed, the summary (CRC, statistics, chunk indexes) by the indexed reader,
// counts per channel, schemas and encodings, timestamps, and every message against its own schema
// and, for the foxglove ones, against @foxglove/schemas' JSON Schemas (ajv).
const fs = require("node:fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { decompress } = require("fzstd");
const { crc32 } = require("@foxglove/crc");
const Ajv = require("ajv");
const foxglove = require("@foxglove/schemas/jsonschema");

const [file, expectFile] = process.argv.slice(2);
const expect = JSON.parse(fs.readFileSync(expectFile, "utf8"));
const bytes = new Uint8Array(fs.readFileSync(file));
const zstd = { zstd: (buf, size) => decompress(buf, new Uint8Array(Number(size))) };
let failures = 0;
const fail = (msg) => { console.error(`FAIL: ${msg}`); failures++; };
const check = (ok, msg) => { if (!ok) fail(msg); };

// 1. every record, streamed, chunk CRCs checked
const stream = new McapStreamReader({ includeChunks: true, decompressHandlers: zstd, validateCrcs: true });
stream.append(bytes);
const counts = {};
const schemas = new Map(), channels = new Map(), perTopic = {}, times = [];
let dataEnd, statistics, footer, dataEndOffset = -1, offset = 0;
for (let rec; (rec = stream.nextRecord()); ) {
  counts[rec.type] = (counts[rec.type] || 0) + 1;
  if (rec.type === "Schema") schemas.set(rec.id, rec);
  if (rec.type === "Channel") channels.set(rec.id, rec);
  if (rec.type === "DataEnd") dataEnd = rec;
  if (rec.type === "Statistics") statistics = rec;
  if (rec.type === "Footer") footer = rec;
  if (rec.type === "Message") {
    const topic = channels.get(rec.channelId).topic;
    (perTopic[topic] = perTopic[topic] || []).push(rec);
    times.push(rec.logTime);
  }
}
check(stream.done(), "the streaming reader did not reach a complete file");
console.log("records:", JSON.stringify(counts));
for (const t of ["Header", "Schema", "Channel", "Chunk", "MessageIndex", "DataEnd", "Statistics",
                 "ChunkIndex", "SummaryOffset", "Footer"])
  check(counts[t] > 0, `no ${t} record`);

// 2. the data section's CRC, recomputed: every byte before the DataEnd record
{
  const dv = new DataView(bytes.buffer, bytes.byteOffset);
  let pos = 8;
  while (pos < bytes.length && bytes[pos] !== 0x0f) pos += 9 + Number(dv.getBigUint64(pos + 1, true));
  dataEndOffset = pos;
  const crc = crc32(bytes.subarray(0, dataEndOffset));
  check(dataEnd && dataEnd.dataSectionCrc === crc,
        `data section CRC ${dataEnd && dataEnd.dataSectionCrc} != recomputed ${crc}`);
}

// 3. schemas, channels and counts
const want = expect.topics;
for (const [topic, w] of Object.entries(want)) {
  const ch = [...channels.values()].find((c) => c.topic === topic);
  if (!ch) { fail(`no channel ${topic}`); continue; }
  const sc = schemas.get(ch.schemaId);
  check(sc && sc.name === w.schema && sc.encoding === "jsonschema", `${topic}: schema ${sc && sc.name}`);
  check(ch.messageEncoding === "json", `${topic}: message encoding ${ch.messageEncoding}`);
  const n = (perTopic[topic] || []).length;
  check(n === w.count, `${topic}: ${n} messages, expected ${w.count}`);
  check(statistics && statistics.channelMessageCounts.get(ch.id) === BigInt(w.count),
        `${topic}: statistics count ${statistics && statistics.channelMessageCounts.get(ch.id)}`);
}
const total = Object.values(want).reduce((a, w) => a + w.count, 0);
check(statistics && statistics.messageCount === BigInt(total), `statistics: ${statistics && statistics.messageCount} messages, expected ${total}`);
check(statistics && statistics.schemaCount === schemas.size && statistics.channelCount === channels.size,
      "statistics: schema or channel count");

// 4. timestamps: non-decreasing in file order, from 0 to the run's end
for (let i = 1; i < times.length; i++)
  if (times[i] < times[i - 1]) { fail(`log time goes back at message ${i}`); break; }
check(times[0] === 0n, `first log time ${times[0]}`);
check(times[times.length - 1] === BigInt(expect.end_ns), `last log time ${times[times.length - 1]}, expected ${expect.end_ns}`);
check(statistics && statistics.messageStartTime === 0n && statistics.messageEndTime === BigInt(expect.end_ns),
      "statistics: message start or end time");

// 5. every message against its own schema, the foxglove ones against @foxglove/schemas
const ajv = new Ajv({ strict: false, allErrors: false });
const decoder = new TextDecoder();
const official = { "foxglove.FrameTransform": foxglove.FrameTransform, "foxglove.SceneUpdate": foxglove.SceneUpdate };
const parsed = {};
for (const [topic, recs] of Object.entries(perTopic)) {
  const ch = [...channels.values()].find((c) => c.topic === topic);
  const sc = schemas.get(ch.schemaId);
  const own = ajv.compile(JSON.parse(decoder.decode(sc.data)));
  const fox = official[sc.name] ? ajv.compile(official[sc.name]) : null;
  parsed[topic] = [];
  let bad = 0;
  for (const r of recs) {
    const msg = JSON.parse(decoder.decode(r.data));
    parsed[topic].push(msg);
    if (!own(msg) && bad++ < 3) fail(`${topic}: against its own schema: ${ajv.errorsText(own.errors)}`);
    if (fox && !fox(msg) && bad++ < 3) fail(`${topic}: against ${sc.name}: ${ajv.errorsText(fox.errors)}`);
  }
}

// 6. what a viewer shows: the frame tree, the vehicle where the run had it, the arm moving
const tf = parsed["/tf"] || [];
const edges = new Set(tf.map((m) => `${m.parent_frame_id}>${m.child_frame_id}`));
for (const e of expect.frames) check(edges.has(e), `no transform ${e}`);
const air = tf.filter((m) => m.child_frame_id === "airframe");
check(air.length && Math.abs(air[0].translation.z - expect.z0) < 1e-9, `airframe z at t = 0: ${air[0] && air[0].translation.z}`);
const link = tf.filter((m) => m.child_frame_id === expect.frames[2].split(">")[1]);
const spread = new Set(link.map((m) => m.rotation.w.toFixed(6))).size;
check(spread > 10, `the first arm frame barely moves (${spread} distinct rotations)`);
const scene = (parsed["/scene"] || [])[0];
check(scene && scene.entities.length === expect.entities, `scene: ${scene && scene.entities.length} entities, expected ${expect.entities}`);

// 7. the summary, through the indexed reader: summary CRC, chunk indexes, every message again
(async () => {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (off, len) => bytes.subarray(Number(off), Number(off + len)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: zstd });
  check(reader.chunkIndexes.length === counts.Chunk, `chunk indexes ${reader.chunkIndexes.length} != chunks ${counts.Chunk}`);
  let n = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) n++;
  check(n === total, `indexed reader: ${n} messages, expected ${total}`);
  console.log(`messages: ${total} on ${channels.size} channels in ${counts.Chunk} chunks; CRCs checked`);
  process.exit(failures ? 1 : 0);
})().catch((e) => { fail(`indexed reader: ${e.message}`); process.exit(1); });
