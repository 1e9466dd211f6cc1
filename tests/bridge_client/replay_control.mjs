// Drives a running hx replay through hx bridge as the live view's page does
// (web/src/replay_bar.js), with Foxglove's own client: waits for
// hx/replay/state, builds hx::ReplayControl from that channel's schema,
// advertises hx/replay/control and sends one control (default: pause), then
// reads hx/replay/state until a state acknowledges it (its control_stamp_ns).
// Driven by python/tests/test_bridge_security.py.
//
//   node replay_control.mjs --url ws://127.0.0.1:PORT --result FILE [--command N]
//
// Writes {capabilities, state_advertised, statuses, stamp_ns, acknowledged,
// paused, ack: the acknowledging state, last: the last state read, errors}
// to --result; exit 1 on any error.
import { writeFileSync } from "node:fs";
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const url = option("--url", "ws://127.0.0.1:8765");
const resultFile = option("--result");
const command = Number(option("--command", "0")); // hx::REPLAY_PAUSE

const result = { url, command, statuses: [], errors: [] };
const fail = (message) => result.errors.push(message);
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const finish = () => {
  if (resultFile) writeFileSync(resultFile, JSON.stringify(result, null, 2) + "\n");
  console.log(JSON.stringify(result));
  process.exit(result.errors.length ? 1 : 0);
};
setTimeout(() => {
  fail("timed out after 60 s");
  finish();
}, 60_000).unref();

async function waitFor(condition, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (condition()) return true;
    await sleep(20);
  }
  return condition();
}

async function main() {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const byTopic = new Map();
  let serverInfo;
  client.on("serverInfo", (info) => (serverInfo = info));
  client.on("advertise", (channels) => channels.forEach((c) => byTopic.set(c.topic, c)));
  client.on("status", (s) => result.statuses.push({ level: s.level, message: s.message }));
  client.on("error", (e) => fail(`client: ${e?.message ?? e}`));
  if (!(await waitFor(() => serverInfo, 10_000))) return fail("no serverInfo");
  result.capabilities = serverInfo.capabilities;
  // The replay's state appears once the bridge has authenticated with the replay.
  result.state_advertised = await waitFor(() => byTopic.has("hx/replay/state"), 30_000);
  if (!result.state_advertised) return fail("hx/replay/state was never advertised");
  const stateChannel = byTopic.get("hx/replay/state");
  const idl = parseIDL(stateChannel.schema); // also defines hx::ReplayControl (as the page uses it)
  const reader = new MessageReader("hx::ReplayState", idl);
  const states = [];
  client.on("message", ({ data }) =>
    states.push(reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength))));
  client.subscribe(stateChannel.id);

  const channel = client.advertise({ topic: "hx/replay/control", encoding: "cdr", schemaName: "hx::ReplayControl" });
  await sleep(300);
  const writer = new MessageWriter("hx::ReplayControl", idl);
  const stamp = BigInt(Date.now()) * 1_000_000n;
  result.stamp_ns = String(stamp);
  const control = writer.writeMessage({ header: { seq: 1n, stamp_ns: stamp, source: "replay_control.mjs" }, command, value: 0 });
  // Sent a few times: the replay's reader may match the bridge's new writer late.
  const acknowledged = () => states.find((s) => BigInt(s.control_stamp_ns) === stamp);
  for (let i = 0; i < 10 && !acknowledged(); i++) {
    client.sendMessage(channel, control);
    await waitFor(acknowledged, 1_000);
  }
  const ack = acknowledged();
  result.acknowledged = ack !== undefined;
  result.paused = ack?.paused;
  if (ack) result.ack = { position_s: ack.position_s, sent: String(ack.sent), paused: ack.paused };
  result.last = states.length ? { position_s: states.at(-1).position_s, sent: String(states.at(-1).sent), paused: states.at(-1).paused } : null;
  if (!ack) fail(`no hx/replay/state acknowledged the control (states read: ${states.length})`);
  client.close();
}

main()
  .catch((e) => fail(e.stack ?? String(e)))
  .finally(() => finish());
