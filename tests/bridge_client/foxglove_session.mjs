// What the Foxglove-client checks share (check.mjs, tests/browser/world_view.mjs):
// a client of hx bridge made with Foxglove's own @foxglove/ws-protocol, its
// channels by id and topic, and each channel's messages decoded with
// @foxglove/omgidl-serialization from the schema the channel advertises.
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";

export const { FoxgloveClient } = wsProtocol;

export const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

/// Polls condition() every 20 ms for up to `ms`; its last value.
export async function waitFor(condition, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (condition()) return true;
    await sleep(20);
  }
  return condition();
}

/// One client of `url`: its server info, channels (by id and topic) and
/// statuses; `fail(text)` hears its errors. `opened` resolves at serverInfo.
export function connect(url, name, fail) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const state = { name, ws, client, channels: new Map(), byTopic: new Map(), statuses: [], serverInfo: undefined };
  state.opened = new Promise((resolve, reject) => {
    client.on("serverInfo", (info) => {
      state.serverInfo = info;
      resolve();
    });
    client.on("error", (e) => reject(e));
  });
  client.on("advertise", (channels) => {
    for (const c of channels) {
      state.channels.set(c.id, c);
      state.byTopic.set(c.topic, c);
    }
  });
  client.on("unadvertise", (ids) => {
    for (const id of ids) {
      const c = state.channels.get(id);
      if (c) state.byTopic.delete(c.topic);
      state.channels.delete(id);
    }
  });
  client.on("status", (s) => state.statuses.push(s));
  client.on("error", (e) => fail(`${name}: ${e?.message ?? e}`));
  return state;
}

const readers = new Map(); // channel id + schema -> MessageReader
/// The decoder of a channel's messages (cdr, omgidl); throws for another encoding.
export function readerFor(channel) {
  const key = `${channel.id}\n${channel.schema}`;
  if (!readers.has(key)) {
    if (channel.encoding !== "cdr" || channel.schemaEncoding !== "omgidl")
      throw new Error(`${channel.topic}: encoding ${channel.encoding}/${channel.schemaEncoding}, expected cdr/omgidl`);
    readers.set(key, new MessageReader(channel.schemaName, parseIDL(channel.schema)));
  }
  return readers.get(key);
}

/// Calls onMessage(message, arrival ms (performance.now()), receive timestamp)
/// for each message of one subscription, decoded; `fail` hears a message that
/// does not decode. Returns the function that stops it.
export function collect(state, subscriptionId, channel, onMessage, fail) {
  const reader = readerFor(channel);
  const listener = (event) => {
    if (event.subscriptionId !== subscriptionId) return;
    const bytes = new Uint8Array(event.data.buffer, event.data.byteOffset, event.data.byteLength);
    let message;
    try {
      message = reader.readMessage(bytes);
    } catch (e) {
      fail(`${channel.topic}: cannot decode: ${e.message}`);
      return;
    }
    onMessage(message, performance.now(), event.timestamp);
  };
  state.client.on("message", listener);
  return () => state.client.off("message", listener);
}
