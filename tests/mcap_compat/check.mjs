// Reads an MCAP file with the official TypeScript libraries and decodes every
// OMG IDL (CDR) message. Used by the ctest "mcap_compat_test" (label compat).
//
//   node check.mjs FILE [--expect EXPECTED.json]
//
// Checks: McapIndexedReader (footer, summary CRC, chunk CRCs, log-time order),
// the data-section CRC, Statistics against the messages read, McapStreamReader
// over the whole file (record structure, chunk CRCs, reaches the footer), and
// for channels whose schema encoding is "omgidl": parseIDL + MessageReader on
// every message (root type = schema name). With --expect, the decoded messages
// must equal EXPECTED.json ({topic: [message, ...]}; 64-bit integers as strings).
// Prints {file, topics: {name: {count, decoded}}, errors: []}; exit 1 on any error.
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32Init, crc32Update, crc32Final } from "@foxglove/crc";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";

const args = process.argv.slice(2);
const file = args[0];
const expectIndex = args.indexOf("--expect");
const expectFile = expectIndex >= 0 ? args[expectIndex + 1] : undefined;
if (!file || (expectIndex >= 0 && !expectFile)) {
  console.error("usage: node check.mjs FILE [--expect EXPECTED.json]");
  process.exit(2);
}

const errors = [];
const topics = {};
const decodedByTopic = {};

// JSON-comparable form: BigInt -> string, typed arrays -> arrays.
function normalize(value) {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, normalize);
  if (Array.isArray(value)) return value.map(normalize);
  if (value && typeof value === "object") {
    const out = {};
    for (const [key, field] of Object.entries(value)) out[key] = normalize(field);
    return out;
  }
  return value;
}

await zstd.isLoaded;
await lz4.isLoaded;
const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
  lz4: (buffer, size) => lz4(buffer, Number(size)),
};

const handle = await open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, size) => {
    const bytes = new Uint8Array(Number(size));
    const { bytesRead } = await handle.read(bytes, 0, bytes.length, Number(offset));
    if (bytesRead !== bytes.length) {
      throw new Error(`short read at ${offset}: ${bytesRead} of ${size} bytes`);
    }
    return bytes;
  },
};

let indexedCounts = new Map();
try {
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });

  if (reader.dataSectionCrc !== undefined) {
    const data = await readable.read(0n, reader.dataEndOffset);
    const crc = crc32Final(crc32Update(crc32Init(), data));
    if (crc !== reader.dataSectionCrc) {
      errors.push(`data section CRC ${crc} != DataEnd ${reader.dataSectionCrc}`);
    }
  }

  const decoders = new Map();
  for (const channel of reader.channelsById.values()) {
    topics[channel.topic] = { count: 0, decoded: 0 };
    const schema = reader.schemasById.get(channel.schemaId);
    if (schema?.encoding !== "omgidl") continue;
    try {
      const definitions = parseIDL(new TextDecoder().decode(schema.data));
      decoders.set(channel.id, new MessageReader(schema.name, definitions));
    } catch (error) {
      errors.push(`channel ${channel.topic}: schema ${schema.name}: ${error.message}`);
    }
  }

  let lastLogTime = -1n;
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    const entry = topics[channel.topic];
    entry.count++;
    indexedCounts.set(message.channelId, (indexedCounts.get(message.channelId) ?? 0) + 1);
    if (message.logTime < lastLogTime) {
      errors.push(`${channel.topic}: log time ${message.logTime} after ${lastLogTime}`);
    }
    lastLogTime = message.logTime;
    const decoder = decoders.get(message.channelId);
    if (!decoder) continue;
    try {
      const decoded = decoder.readMessage(message.data);
      entry.decoded++;
      (decodedByTopic[channel.topic] ??= []).push(normalize(decoded));
    } catch (error) {
      errors.push(`${channel.topic} sequence ${message.sequence}: decode failed: ${error.message}`);
    }
  }

  let metadataCount = 0;
  for await (const metadata of reader.readMetadata()) {
    if (typeof metadata.name !== "string" || !(metadata.metadata instanceof Map)) {
      errors.push("malformed Metadata record");
    }
    metadataCount++;
  }

  const stats = reader.statistics;
  if (!stats) {
    errors.push("no Statistics record");
  } else {
    const total = [...indexedCounts.values()].reduce((a, b) => a + b, 0);
    if (stats.messageCount !== BigInt(total)) {
      errors.push(`Statistics message_count ${stats.messageCount} != ${total} messages read`);
    }
    for (const [channelId, count] of stats.channelMessageCounts) {
      if (BigInt(indexedCounts.get(channelId) ?? 0) !== count) {
        errors.push(`Statistics channel ${channelId}: ${count} != ${indexedCounts.get(channelId) ?? 0}`);
      }
    }
    if (stats.metadataCount !== metadataCount) {
      errors.push(`Statistics metadata_count ${stats.metadataCount} != ${metadataCount} records read`);
    }
    if (stats.chunkCount !== reader.chunkIndexes.length) {
      errors.push(`Statistics chunk_count ${stats.chunkCount} != ${reader.chunkIndexes.length} chunk indexes`);
    }
  }
} catch (error) {
  errors.push(`McapIndexedReader: ${error.message}`);
}
await handle.close();

try {
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(await readFile(file));
  const streamCounts = new Map();
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Message") {
      streamCounts.set(record.channelId, (streamCounts.get(record.channelId) ?? 0) + 1);
    }
  }
  if (!stream.done()) errors.push(`McapStreamReader: did not reach the footer (${stream.bytesRemaining()} bytes left)`);
  for (const [channelId, count] of streamCounts) {
    if (indexedCounts.get(channelId) !== count) {
      errors.push(`McapStreamReader: channel ${channelId} has ${count} messages, indexed reader ${indexedCounts.get(channelId)}`);
    }
  }
  if (streamCounts.size !== indexedCounts.size) errors.push("McapStreamReader: channel sets differ");
} catch (error) {
  errors.push(`McapStreamReader: ${error.message}`);
}

if (expectFile) {
  const expected = JSON.parse(await readFile(expectFile, "utf8"));
  for (const [topic, messages] of Object.entries(expected)) {
    const actual = decodedByTopic[topic] ?? [];
    if (actual.length !== messages.length) {
      errors.push(`${topic}: decoded ${actual.length} messages, expected ${messages.length}`);
      continue;
    }
    for (let i = 0; i < messages.length; i++) {
      const want = JSON.stringify(messages[i]);
      const got = JSON.stringify(actual[i]);
      if (want !== got) {
        errors.push(`${topic} message ${i}: decoded ${got}, expected ${want}`);
        break;
      }
    }
  }
}

console.log(JSON.stringify({ file, topics, errors }, null, 2));
process.exit(errors.length === 0 ? 0 : 1);
