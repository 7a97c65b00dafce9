// Independent checks of an MCAP file written by stepaside, with the reference TypeScript
// implementations (issue 8, docs/mcap.md):
//   - it opens with @mcap/core's McapIndexedReader (so Foxglove takes the indexed path) and
//     every message reads back with CRC validation; the stream reader validates every CRC too;
//   - every `cdr` message decodes with @foxglove/rosmsg2-serialization from its ros2msg schema;
//   - every `json` message validates against its schema from @foxglove/schemas and against the
//     schema text in the file.
// Usage: node validate_mcap.mjs FILE.mcap [--topics /a,/b]   (exit status 1 on any failure)
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import * as foxgloveSchemas from "@foxglove/schemas/jsonschema.js";
import Ajv from "ajv";

const args = process.argv.slice(2);
const file = args[0];
const topicsAt = args.indexOf("--topics");
const expectedTopics = topicsAt >= 0 ? args[topicsAt + 1].split(",") : [];
if (!file) {
  console.error("usage: node validate_mcap.mjs FILE.mcap [--topics /a,/b]");
  process.exit(2);
}

const failures = [];
const fail = (what) => {
  if (failures.length < 20) console.error(`FAIL ${what}`);
  failures.push(what);
};
const decompressHandlers = await loadDecompressHandlers();

// 1. Indexed read, as Foxglove does it.
const handle = await open(file, "r");
const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
if (reader.chunkIndexes.length === 0) fail("no chunk indexes: Foxglove would not take the indexed path");
if (reader.channelsById.size === 0) fail("no channels in the summary");
if (!reader.statistics) fail("no Statistics record");

const ajv = new Ajv({ strict: false });
const validators = new Map();  // schema id -> {ours, foxglove} or {cdr}
for (const [id, schema] of reader.schemasById) {
  const text = new TextDecoder().decode(schema.data);
  if (schema.encoding === "ros2msg") {
    validators.set(id, { cdr: new MessageReader(parse(text, { ros2: true })) });
  } else if (schema.encoding === "jsonschema") {
    const reference = foxgloveSchemas[schema.name.replace(/^foxglove\./, "")];
    if (!schema.name.startsWith("foxglove.") || !reference) fail(`schema ${schema.name}: not a Foxglove schema`);
    validators.set(id, {
      ours: ajv.compile(JSON.parse(text)),
      foxglove: reference ? ajv.compile(reference) : undefined,
    });
  } else {
    fail(`schema ${schema.name}: unexpected encoding ${schema.encoding}`);
  }
}

const perTopic = new Map();
let count = 0;
for await (const m of reader.readMessages({ validateCrcs: true })) {
  ++count;
  const channel = reader.channelsById.get(m.channelId);
  perTopic.set(channel.topic, (perTopic.get(channel.topic) ?? 0) + 1);
  const v = validators.get(channel.schemaId);
  const where = `${channel.topic} #${m.sequence} at ${m.logTime} ns`;
  if (!v) {
    fail(`${where}: channel has no schema`);
    continue;
  }
  if (v.cdr) {
    if (channel.messageEncoding !== "cdr") fail(`${where}: ros2msg schema on a ${channel.messageEncoding} channel`);
    let decoded;
    try {
      decoded = v.cdr.readMessage(m.data);
    } catch (e) {
      fail(`${where}: CDR does not decode: ${e.message}`);
      continue;
    }
    if (decoded.point_step !== undefined) {
      const expected = decoded.width * decoded.height * decoded.point_step;
      if (decoded.data.length !== expected) fail(`${where}: PointCloud2 data ${decoded.data.length} bytes, expected ${expected}`);
      if (!decoded.fields.some((f) => f.name === "timestamp")) fail(`${where}: PointCloud2 without per-point time`);
    }
    if (decoded.header && decoded.header.stamp.sec * 1e9 + decoded.header.stamp.nanosec > Number(m.logTime) + 1e9)
      fail(`${where}: header stamp after the log time`);
  } else {
    if (channel.messageEncoding !== "json") fail(`${where}: jsonschema on a ${channel.messageEncoding} channel`);
    let json;
    try {
      json = JSON.parse(new TextDecoder().decode(m.data));
    } catch (e) {
      fail(`${where}: not JSON: ${e.message}`);
      continue;
    }
    if (!v.ours(json)) fail(`${where}: invalid against the file's schema: ${ajv.errorsText(v.ours.errors)}`);
    if (v.foxglove && !v.foxglove(json))
      fail(`${where}: invalid against @foxglove/schemas: ${ajv.errorsText(v.foxglove.errors)}`);
  }
}
await handle.close();
if (reader.statistics && BigInt(count) !== reader.statistics.messageCount)
  fail(`read ${count} messages, Statistics says ${reader.statistics.messageCount}`);
for (const topic of expectedTopics) if (!perTopic.get(topic)) fail(`no messages on ${topic}`);

// 2. Stream read of the whole file, validating the chunk and data section CRCs.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(await readFile(file));
let streamed = 0;
let dataEnd = false;
try {
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Message") ++streamed;
    if (rec.type === "DataEnd") dataEnd = true;
  }
  if (!stream.done()) fail("stream reader did not reach the end of the file");
} catch (e) {
  fail(`stream read: ${e.message}`);
}
if (!dataEnd) fail("no DataEnd record");
if (streamed !== count) fail(`stream read ${streamed} messages, indexed read ${count}`);

const topics = [...perTopic].map(([t, n]) => `${t} ${n}`).join(", ");
console.log(`${file}: ${count} messages in ${reader.chunkIndexes.length} chunks (${topics})`);
console.log(failures.length === 0 ? "ok" : `${failures.length} problems`);
process.exit(failures.length === 0 ? 0 : 1);
