// Checks hx bridge with Foxglove's own client (@foxglove/ws-protocol) and
// decoder (@foxglove/omgidl-serialization) against a running simulated
// platform. Driven by the ctest "bridge_client_test" (components/bridge/test).
//
//   node check.mjs --url ws://127.0.0.1:PORT --result FILE [--late TOPIC]
//                  [--publish TOPIC --publish-schema IDL_FILE]   (hx/replay/control, hx::ReplayControl)
//
// 1. lists the advertised topics (omgidl schema, cdr encoding);
// 2. prints "LISTED" (the driver then starts the node of --late);
// 3. subscribes to hx/cable/a/state at full rate: decodes every message from
//    the advertised schema (tensions finite, seq increasing) and measures the
//    rate over 2.5 s (again, up to 3 windows, when the gateway itself
//    published fewer than 950 Hz in the window: a stalled host), while a second client subscribed to the same topic has
//    stopped reading (its socket paused);
// 4. subscribes with the hx extension maxRateHz: 60 and measures that rate;
// 5. waits for --late to be advertised (a topic that appeared after the
//    client connected) and decodes its latched sample;
// 6. resumes the paused client, which must be told of its dropped messages;
// 7. with --publish: advertises that topic, sends a payload that is not its
//    type (must be refused with a status) and a good one (the driver checks
//    it with hx echo), and checks that an unlisted topic is refused;
// 8. GET / and a path outside the web root over HTTP.
// Writes {checks..., errors: []} to --result; exit 1 on any error.
import { readFileSync, writeFileSync } from "node:fs";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageWriter } from "@foxglove/omgidl-serialization";

import { collect as collectOf, connect as connectTo, readerFor, sleep, waitFor } from "./foxglove_session.mjs";

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const url = option("--url", "ws://127.0.0.1:8765");
const resultFile = option("--result");
const publishTopic = option("--publish");
const lateTopic = option("--late");
const publishSchemaFile = option("--publish-schema"); // the IDL of the --publish topic's type (hx::self_contained_idl)
const publishType = option("--publish-type", "hx::ReplayControl");

const result = { url, errors: [] };
const fail = (message) => {
  result.errors.push(message);
  console.error("check: " + message);
};
const finish = (code) => {
  if (resultFile) writeFileSync(resultFile, JSON.stringify(result, null, 2) + "\n");
  console.log(JSON.stringify(result));
  process.exit(code ?? (result.errors.length ? 1 : 0));
};
setTimeout(() => {
  fail("timed out after 100 s");
  finish(1);
}, 100_000).unref();

const connect = (name) => connectTo(url, name, fail);
const collect = (state, subscriptionId, channel, onMessage) => collectOf(state, subscriptionId, channel, onMessage, fail);

// Rate of a subscription over `windowMs` after `warmupMs`, with the checks
// of every CableState decoded.
async function measureCableState(state, subscriptionId, channel, warmupMs, windowMs) {
  let count = 0;
  let lastSeq = -1n;
  let seqErrors = 0;
  let nonFinite = 0;
  let firstSeq;
  let lastInWindowSeq;
  let windowStart = Infinity;
  let windowEnd = Infinity;
  let sample;
  const stop = collect(state, subscriptionId, channel, (m, now) => {
    const seq = BigInt(m.header.seq);
    if (lastSeq >= 0n && seq <= lastSeq) seqErrors++;
    lastSeq = seq;
    for (const t of m.tension_n) if (!Number.isFinite(t)) nonFinite++;
    if (now >= windowStart && now < windowEnd) {
      if (count === 0) firstSeq = seq;
      lastInWindowSeq = seq;
      count++;
      sample = m;
    }
  });
  await sleep(warmupMs);
  windowStart = performance.now();
  windowEnd = windowStart + windowMs;
  await sleep(windowMs + 50);
  stop();
  const published = firstSeq !== undefined ? Number(lastInWindowSeq - firstSeq) + 1 : 0;
  return {
    received: count,
    rate_hz: (count * 1000) / windowMs,
    writer_samples_in_window: published,
    seq_errors: seqErrors,
    non_finite_tensions: nonFinite,
    tension_n: sample ? Array.from(sample.tension_n) : [],
  };
}

async function main() {
  const a = connect("client A");
  await a.opened;
  result.server = a.serverInfo.name;
  result.capabilities = a.serverInfo.capabilities;
  if (!(await waitFor(() => a.byTopic.has("hx/cable/a/state") && a.byTopic.has("hx/cable/a/effector"), 20_000)))
    fail(`hx/cable/a/state and hx/cable/a/effector not advertised; got ${[...a.byTopic.keys()].join(", ")}`);
  result.topics = [...a.byTopic.keys()].sort();
  for (const c of a.channels.values()) {
    try {
      readerFor(c);
    } catch (e) {
      fail(`${c.topic}: schema ${c.schemaName} does not parse: ${e.message}`);
    }
  }
  if (lateTopic && a.byTopic.has(lateTopic)) fail(`${lateTopic} is advertised before its node started`);
  console.log("LISTED");
  const cable = a.byTopic.get("hx/cable/a/state");
  if (!cable) return;

  // The slow client: subscribed, then stops reading.
  const b = connect("client B");
  await b.opened;
  await waitFor(() => b.byTopic.has("hx/cable/a/state"), 5_000);
  const bSubscription = b.client.subscribe(b.byTopic.get("hx/cable/a/state").id);
  let bReceived = 0;
  b.client.on("message", (e) => {
    if (e.subscriptionId === bSubscription) bReceived++;
  });
  await sleep(300);
  b.ws.pause(); // ws stops reading its socket (TCP backs up to the bridge)
  const bBeforePause = bReceived;

  // Full rate on client A while B does not read.
  // A window in which the gateway itself published fewer than 950 samples
  // (a stalled host, not the bridge) is measured again, up to 3 windows;
  // every window is reported.
  const full = a.client.subscribe(cable.id);
  result.full_rate_windows = [];
  for (let attempt = 0; attempt < 3; attempt++) {
    result.full_rate = await measureCableState(a, full, cable, attempt === 0 ? 500 : 0, 2500);
    result.full_rate_windows.push(result.full_rate.rate_hz);
    if (result.full_rate.rate_hz >= 950 || result.full_rate.writer_samples_in_window * 0.4 >= 950) break;
  }
  a.client.unsubscribe(full);
  const r = result.full_rate;
  if (r.rate_hz < 950) fail(`full rate ${r.rate_hz.toFixed(1)} Hz < 950 Hz (writer: ${r.writer_samples_in_window} samples in the window)`);
  if (r.seq_errors) fail(`${r.seq_errors} messages with a seq not above the previous one`);
  if (r.non_finite_tensions) fail(`${r.non_finite_tensions} non-finite tensions`);
  if (r.tension_n.length !== 8) fail(`tension_n has ${r.tension_n.length} values, expected 8`);

  // maxRateHz: 60 (the hx extension; FoxgloveClient.subscribe has no field for it).
  await sleep(100);
  const limitedId = 1000;
  a.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: limitedId, channelId: cable.id, maxRateHz: 60 }] }));
  result.limited_rate = await measureCableState(a, limitedId, cable, 500, 3000);
  a.client.unsubscribe(limitedId);
  const l = result.limited_rate;
  if (l.rate_hz < 54 || l.rate_hz > 66) fail(`maxRateHz 60 gave ${l.rate_hz.toFixed(1)} Hz (expected 60 +- 10 %)`);
  if (l.seq_errors || l.non_finite_tensions) fail("maxRateHz 60: bad messages");

  // A topic that appeared after the client connected.
  if (lateTopic) {
    if (!(await waitFor(() => a.byTopic.has(lateTopic), 20_000))) fail(`${lateTopic} was never advertised`);
    else {
      const late = a.byTopic.get(lateTopic);
      let lateMessage;
      const id = a.client.subscribe(late.id);
      const stop = collect(a, id, late, (m) => (lateMessage = m));
      await waitFor(() => lateMessage !== undefined, 5_000);
      stop();
      result.late = { topic: lateTopic, schemaName: late.schemaName, decoded: lateMessage !== undefined };
      if (!lateMessage) fail(`${lateTopic}: no (latched) message after subscribing`);
      else result.late.source = lateMessage.header?.source;
    }
  }

  // The paused client resumes: it kept its connection and is told of its drops.
  result.slow_client = { received_before_pause: bBeforePause };
  await sleep(1200);  // a figures tick of the bridge (1 s) notices the drops
  b.ws.resume();
  const told = await waitFor(() => b.statuses.some((s) => s.id === "hx.dropped"), 8_000);
  const dropStatus = b.statuses.find((s) => s.id === "hx.dropped");
  result.slow_client.received_total = bReceived;
  result.slow_client.status = dropStatus?.message;
  if (!told) fail("the paused client was not told of dropped messages");
  b.client.close();

  if (publishTopic) await checkPublish(a);
  await checkHttp();
  a.client.close();
}

async function checkPublish(a) {
  const publish = (result.publish = {});
  if (!a.serverInfo.capabilities.includes("clientPublish")) {
    fail("no clientPublish capability with --allow-publish");
    return;
  }
  const statusCount = () => a.statuses.filter((s) => s.level === 2).length;
  const before = statusCount();
  a.client.advertise({ topic: "hx/cable/a/command", encoding: "cdr", schemaName: "hx::CableCommand" });
  await waitFor(() => statusCount() > before, 3_000);
  publish.unlisted_refused = a.statuses.slice(before).some((s) => s.level === 2 && s.message.includes("hx/cable/a/command"));
  if (!publish.unlisted_refused) fail("advertising hx/cable/a/command (not in --allow-publish) was not refused");

  const channel = a.client.advertise({ topic: publishTopic, encoding: "cdr", schemaName: publishType });
  await sleep(300);
  const beforeBad = statusCount();
  a.client.sendMessage(channel, new Uint8Array([0x00, 0x01, 0x00, 0x00, 0x07, 0x00]));
  await waitFor(() => statusCount() > beforeBad, 3_000);
  const badStatus = a.statuses.slice(beforeBad).find((s) => s.level === 2);
  publish.bad_payload_refused = badStatus !== undefined;
  publish.bad_payload_status = badStatus?.message;
  if (!badStatus) fail(`a payload that is not a ${publishType} was not refused`);

  const writer = new MessageWriter(publishType, parseIDL(readFileSync(publishSchemaFile, "utf8")));
  const good = writer.writeMessage({
    header: { seq: 1n, stamp_ns: BigInt(Date.now()) * 1_000_000n, source: "bridge_client" },
    command: 6,
    value: 12.5,
  });
  const beforeGood = statusCount();
  // Sent a few times over 1 s: the driver's reader may join late (the topic is transient local anyway).
  for (let i = 0; i < 3; i++) {
    a.client.sendMessage(channel, good);
    await sleep(300);
  }
  publish.good_payload_refused = statusCount() > beforeGood;
  if (publish.good_payload_refused) fail(`a good ${publishType} was refused: ${a.statuses.at(-1)?.message}`);
  console.log("PUBLISHED");
}

async function checkHttp() {
  const base = url.replace(/^ws:/, "http:").replace(/\/$/, "");
  const http = (result.http = {});
  try {
    const index = await fetch(base + "/");
    http.index_status = index.status;
    http.index_type = index.headers.get("content-type");
    http.index_body = (await index.text()).slice(0, 60);
    const js = await fetch(base + "/app.js");
    http.js_type = js.headers.get("content-type");
    const outside = await fetch(base + "/%2e%2e/%2e%2e/etc/passwd");
    http.outside_status = outside.status;
    const missing = await fetch(base + "/missing.html");
    http.missing_status = missing.status;
  } catch (e) {
    fail(`HTTP: ${e.message}`);
    return;
  }
  if (http.index_status !== 200 || !String(http.index_type).startsWith("text/html")) fail(`GET / gave ${http.index_status} ${http.index_type}`);
  if (!String(http.js_type).startsWith("text/javascript")) fail(`GET /app.js gave ${http.js_type}`);
  if (http.outside_status !== 404 || http.missing_status !== 404) fail(`outside/missing gave ${http.outside_status}/${http.missing_status}`);
}

main()
  .catch((e) => fail(e.stack ?? String(e)))
  .finally(() => finish());
