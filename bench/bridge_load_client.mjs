// One Foxglove client for bench/bridge_load.sh: subscribes to every topic
// hx bridge advertises, at full rate, and reads every message. Prints one
// JSON line when --seconds are over: messages and bytes per second.
//   node bench/bridge_load_client.mjs --url ws://127.0.0.1:PORT --seconds S
// Uses tests/bridge_client's pinned packages (deploy/install-deps).
import { createRequire } from "node:module";
import { fileURLToPath } from "node:url";
import path from "node:path";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "../tests/bridge_client/package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const url = option("--url", "ws://127.0.0.1:8765");
const seconds = Number(option("--seconds", "20"));

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const subscribed = new Set();
let messages = 0, bytes = 0, start = 0;
client.on("advertise", (channels) => {
  for (const c of channels) {
    if (subscribed.has(c.id)) continue;
    subscribed.add(c.id);
    client.subscribe(c.id);
  }
});
client.on("message", ({ data }) => {
  if (start === 0) start = performance.now();
  messages += 1;
  bytes += data.byteLength;
});
client.on("error", (e) => {
  console.error("bridge_load_client: " + (e?.message ?? e));
  process.exit(1);
});
setTimeout(() => {
  const s = (performance.now() - start) / 1000;
  console.log(JSON.stringify({ channels: subscribed.size, messages_per_s: messages / s, kbytes_per_s: bytes / s / 1024 }));
  process.exit(0);
}, seconds * 1000);
