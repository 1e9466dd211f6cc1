// hx live view: the page hx bridge serves (docs/live_view.md).
//
// Connects to the bridge over the Foxglove WebSocket protocol (the page's own
// host and port, or ?ws=ws://host:port/), subscribes to the topics below as
// they are advertised, decodes each message's CDR with the channel's own
// omgidl schema (@foxglove/omgidl-parser + @foxglove/omgidl-serialization),
// and shows:
//   - hx/view/scene, hx/view/live (foxglove.SceneUpdate) placed through
//     hx/view/transforms (foxglove.FrameTransforms): the 3-D view;
//   - every platform's hx/cable/{platform}/state (hx::CableState, tension_n[8],
//     at most 60 Hz) and every glove's hx/glove/{glove}/state (hx::GloveState,
//     fingers[5].bend): one strip chart per device, named after it, made when
//     its topic is first advertised (platforms first, then gloves, by name);
//   - hx/diagnostics/status (hx::ComponentStatus): the `hx status` table;
//   - hx/replay/state (hx::ReplayState): while a replay runs, its timeline,
//     which drives it through hx/replay/control (replay_bar.js).
// The camera frames the devices (presets: workspace, whole scene, a
// platform, follow a hand); the plots follow the device chosen.
// It depends on topics only, so it shows a live lab and `hx replay FILE` alike.
// window.hxView holds counters for tests (tests/browser/live_view.mjs).

import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

import { FoxgloveClient } from "./foxglove_client.js";
import { REPLAY_STATE, ReplayBar } from "./replay_bar.js";
import { SceneView } from "./scene_view.js";
import { StatusTable } from "./status_table.js";
import { StripChart } from "./strip_chart.js";

const STRING_COLORS = ["#e6194b", "#f58231", "#ffe119", "#bfef45", "#3cb44b", "#42d4f4", "#4363d8", "#f032e6"];
const FINGER_COLORS = ["#ff7f0e", "#2ca02c", "#1f77b4", "#9467bd", "#d62728"];
const FINGER_NAMES = ["thumb", "index", "middle", "ring", "little"];
const SCENE_MIN_INTERVAL_MS = 30; // the 3-D view draws at most ~33 times a second
const STATUS_INTERVAL_MS = 500;

const view = {
  animationFrames: 0, // animation frames of the drawing loop
  plotFrames: 0, // animation frames in which a plot was redrawn
  sceneRenders: 0, // 3-D renders
  sceneEntities: 0, // entities held now
  statusRows: 0, // rows of the status table now
  statusComponents: [], // their names
  errors: 0, // errors reported on the page (each also on the console)
  errorMessages: [],
  messages: {}, // topic -> messages decoded
  connected: false,
  connections: 0,
  channels: 0,
  tensions: null, // the newest tension_n (of any platform)
  bends: null, // the newest fingers[].bend (of any glove)
  tensionsOf: {}, // platform -> its newest tension_n
  bendsOf: {}, // glove -> its newest fingers[].bend
  charts: [], // the charts made, in order: "platform/a", "glove/right", ...
  shownCharts: [], // those shown for the chosen device
  preset: "workspace", // the camera preset / device chosen
  presets: [], // those offered
  legend: null, // { min, max } of the string colours (N), from hx/view/live
  wrenchOf: {}, // platform -> the force of its newest platform_{p}/wrench (N), from hx/view/live
  frozen: false, // tests: no 3-D render while set (the projection stays the drawn one)
  url: "",
};
window.hxView = view;

function reportError(text) {
  ++view.errors;
  if (view.errorMessages.length < 20) view.errorMessages.push(text);
  console.error(`hx view: ${text}`);
  const box = document.getElementById("errors");
  box.hidden = false;
  box.textContent = view.errorMessages.join("\n");
}
window.addEventListener("error", (e) => reportError(`script error: ${e.message}`));
window.addEventListener("unhandledrejection", (e) => reportError(`unhandled rejection: ${e.reason}`));

function websocketUrl() {
  const parameter = new URLSearchParams(location.search).get("ws");
  if (parameter) return parameter;
  if (location.protocol === "http:" || location.protocol === "https:")
    return `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/`;
  return "ws://127.0.0.1:8765/";
}

// ---- the panels ---------------------------------------------------------------

let scene = null;
try {
  scene = new SceneView(document.getElementById("scene"), document.getElementById("labels"));
} catch (e) {
  reportError(`3-D view unavailable (WebGL): ${e.message}`);
}
const statusTable = new StatusTable(document.querySelector("#status tbody"));

function stampSeconds(header, receiveTimeNs) {
  const ns = header && header.stamp_ns > 0n ? header.stamp_ns : receiveTimeNs;
  return Number(ns) / 1e9;
}

// ---- the devices' charts -------------------------------------------------------
// One strip chart per device, made when its state topic is first advertised
// (hx/cable/NAME/state, hx/glove/NAME/state: the topic patterns of
// docs/architecture.md, "Devices are instances").
const DEVICE_NAME = "([a-z][a-z0-9_]{0,19})";
const DEVICE_TOPICS = [
  {
    kind: "platform",
    order: 0,
    pattern: new RegExp(`^hx/cable/${DEVICE_NAME}/state$`),
    chart: (name) => ({
      title: `platform ${name} · string tensions`,
      unit: "N",
      labels: STRING_COLORS.map((_, i) => `T${i + 1}`),
      colors: STRING_COLORS,
      yMin: 0,
      yMax: 10,
    }),
    handle(chart, name, m, receiveTimeNs) {
      const tensions = Array.from(m.tension_n);
      chart.push(stampSeconds(m.header, receiveTimeNs), tensions);
      view.tensions = tensions;
      view.tensionsOf[name] = tensions;
    },
  },
  {
    kind: "glove",
    order: 1,
    pattern: new RegExp(`^hx/glove/${DEVICE_NAME}/state$`),
    chart: (name) => ({
      title: `glove ${name} · finger bends`,
      unit: "0 open .. 1 closed",
      labels: FINGER_NAMES,
      colors: FINGER_COLORS,
      yMin: 0,
      yMax: 1,
      fixedY: true,
    }),
    handle(chart, name, m, receiveTimeNs) {
      const bends = m.fingers.map((f) => f.bend);
      chart.push(stampSeconds(m.header, receiveTimeNs), bends);
      view.bends = bends;
      view.bendsOf[name] = bends;
    },
  },
];
const charts = new Map(); // topic -> { chart, kind, name, order }

/// The chart of a device's state topic (made on first sight, its canvas
/// placed among the others by kind and name), or null for another topic.
function deviceTopic(topic) {
  for (const device of DEVICE_TOPICS) {
    const match = device.pattern.exec(topic);
    if (!match) continue;
    const name = match[1];
    let entry = charts.get(topic);
    if (!entry) {
      const canvas = document.createElement("canvas");
      canvas.setAttribute("aria-label", `${device.kind} ${name}, ${topic}`);
      canvas.dataset.device = `${device.kind}/${name}`;
      entry = { chart: new StripChart(canvas, device.chart(name)), kind: device.kind, name, order: device.order, canvas };
      const after = [...charts.values()]
        .filter((e) => e.order < entry.order || (e.order === entry.order && e.name < name))
        .map((e) => e.canvas);
      const plots = document.getElementById("plots");
      const next = [...plots.children].find((c) => !after.includes(c));
      plots.insertBefore(canvas, next ?? null);
      charts.set(topic, entry);
      view.charts = [...plots.children].map((c) => c.dataset.device);
    }
    return { maxRateHz: 60, handle: (m, receiveTimeNs) => device.handle(entry.chart, name, m, receiveTimeNs) };
  }
  return null;
}
// The world-wide topics the page shows: how to subscribe and what to do with a message.
const TOPICS = {
  "hx/diagnostics/status": {
    handle(m) {
      statusTable.update(m);
    },
  },
  "hx/view/scene": {
    handle(m) {
      scene?.applySceneUpdate(m, "hx/view/scene");
    },
  },
  // 15 Hz for the eye: decoding a live update in the page costs far more
  // than drawing a plot, and a starved page must keep its plots.
  "hx/view/live": {
    maxRateHz: 15,
    newestOnly: true,
    handle(m) {
      showLegend(m);
      scene?.applySceneUpdate(m, "hx/view/live");
    },
  },
  [REPLAY_STATE]: {
    handle(m) {
      replayBar.update(m);
      // The plots' time axis in the replay's log time.
      const origin = m.start_ns > 0n ? Number(m.start_ns) / 1e9 : null;
      for (const { chart } of charts.values()) chart.setTimeOrigin(origin);
    },
  },
  "hx/view/transforms": {
    maxRateHz: 15,
    newestOnly: true,
    handle(m) {
      scene?.applyFrameTransforms(m);
    },
  },
};

// ---- the devices in the 3-D view ---------------------------------------------------

/// The strings' colour scale (hx_view's tension_color: blue at Tmin, green,
/// red at Tmax), its ends from platform_*/strings' metadata; the requested
/// forces from platform_*/wrench.
function showLegend(update) {
  for (const e of update.entities ?? []) {
    const meta = Object.fromEntries((e.metadata ?? []).map((kv) => [kv.key, kv.value]));
    const platform = /^platform_(.+)\/(strings|wrench)$/.exec(e.id);
    if (!platform) continue;
    if (platform[2] === "wrench") view.wrenchOf[platform[1]] = Number(meta["force N"]);
    else if (meta.tension_min_n !== undefined && meta.tension_max_n !== undefined) {
      const min = Number(meta.tension_min_n);
      const max = Number(meta.tension_max_n);
      if (view.legend?.min === min && view.legend?.max === max) continue;
      view.legend = { min, max };
      const legend = document.getElementById("legend");
      legend.hidden = false;
      legend.querySelector(".min").textContent = `${min.toFixed(1)} N`;
      legend.querySelector(".max").textContent = `${max.toFixed(1)} N`;
    }
  }
}

/// The camera presets and devices offered: the workspace, the whole scene,
/// each platform and each hand (from hx_view's entities and the devices' topics).
function updatePresets() {
  const devices = new Set(scene ? scene.devices() : []);
  for (const { kind, name } of charts.values()) devices.add(kind === "platform" ? `platform_${name}` : `hand_${name}`);
  const presets = [
    ["workspace", "workspace (the devices)"],
    ["scene", "whole scene"],
    ...[...devices].sort().map((d) => {
      const [, kind, name] = /^(platform|hand)_(.+)$/.exec(d);
      return kind === "platform" ? [`platform:${name}`, `platform ${name}`] : [`hand:${name}`, `follow hand ${name}`];
    }),
  ];
  const keys = presets.map(([k]) => k).join(",");
  if (keys === view.presets.join(",")) return;
  view.presets = presets.map(([k]) => k);
  const select = document.getElementById("preset");
  select.replaceChildren(...presets.map(([value, text]) => new Option(text, value, false, value === view.preset)));
}

/// The chosen device's charts only (a platform: its tensions; a hand: its
/// glove's bends); every chart for the workspace and the whole scene.
function showChartsFor(preset) {
  const [kind, name] = preset.split(":");
  for (const entry of charts.values()) {
    const chartKind = entry.kind === "platform" ? "platform" : "hand";
    entry.canvas.hidden = name !== undefined && !(chartKind === kind && entry.name === name);
  }
  view.shownCharts = [...charts.values()].filter((e) => !e.canvas.hidden).map((e) => `${e.kind}/${e.name}`);
}

function choosePreset(preset) {
  view.preset = preset;
  if (scene) scene.setPreset(preset);
  showChartsFor(preset);
}
document.getElementById("preset").addEventListener("change", (e) => choosePreset(e.target.value));
document.getElementById("on-top").addEventListener("change", (e) => {
  if (!scene) return;
  scene.devicesOnTop = e.target.checked;
  scene.dirty = true;
});

// ---- the replay ---------------------------------------------------------------------

/// A replay sought back (or started a new pass): what is newer than the new
/// position goes from the plots and the 3-D view's live entities.
function replaySought(positionS, startNs) {
  const atNs = startNs + BigInt(Math.round(positionS * 1e9));
  for (const { chart } of charts.values()) chart.clearAfter(Number(atNs) / 1e9);
  scene?.removeNewerThan("hx/view/live", atNs);
  ++view.replaySeeks;
}
view.replaySeeks = 0;

// ---- the connection ---------------------------------------------------------------

const subscriptions = new Map(); // subscription id -> { channel, topic, reader, failed }
const subscriptionOfChannel = new Map(); // channel id -> subscription id
const readerCache = new Map(); // schemaName + schema -> MessageReader

function readerFor(channel) {
  const key = `${channel.schemaName}\n${channel.schema}`;
  let reader = readerCache.get(key);
  if (!reader) {
    reader = new MessageReader(channel.schemaName, parseIDL(channel.schema));
    readerCache.set(key, reader);
  }
  return reader;
}

function setConnection(state, text) {
  const element = document.getElementById("connection");
  element.className = `connection ${state}`;
  element.querySelector(".text").textContent = text;
}

function describeConnection() {
  const shown = [...subscriptions.values()].map((s) => s.topic).length;
  setConnection("connected", `${view.url} · ${view.channels} topics, ${shown} shown`);
}

view.url = websocketUrl();
setConnection("connecting", `connecting to ${view.url}`);
const client = new FoxgloveClient(view.url, {
  onOpen() {
    view.connected = true;
    ++view.connections;
    subscriptions.clear();
    subscriptionOfChannel.clear();
    scene?.clear();
    view.channels = 0;
    describeConnection();
  },
  onClose() {
    if (view.connected) console.warn(`hx view: connection to ${view.url} lost; reconnecting`);
    view.connected = false;
    view.channels = 0;
    subscriptions.clear();
    subscriptionOfChannel.clear();
    setConnection("disconnected", `no bridge at ${view.url} (retrying every second)`);
  },
  onServerInfo(info) {
    document.getElementById("server").textContent = info.name ?? "";
    replayBar.setServer(info.capabilities);
  },
  onAdvertise(channel) {
    view.channels = client.channels.size;
    if (channel.topic === REPLAY_STATE) replayBar.setStateChannel(channel);
    const topic = TOPICS[channel.topic] ?? deviceTopic(channel.topic);
    if (topic && !subscriptionOfChannel.has(channel.id)) {
      if (channel.encoding !== "cdr" || channel.schemaEncoding !== "omgidl") {
        reportError(`${channel.topic}: encoding ${channel.encoding}/${channel.schemaEncoding}, expected cdr/omgidl`);
      } else {
        let reader;
        try {
          reader = readerFor(channel);
        } catch (e) {
          reportError(`${channel.topic}: schema ${channel.schemaName} does not parse: ${e.message}`);
        }
        if (reader) {
          const id = client.subscribe(channel.id, { maxRateHz: topic.maxRateHz });
          subscriptions.set(id, {
            channel,
            topic: channel.topic,
            reader,
            handler: topic.handle,
            newestOnly: topic.newestOnly === true,
            failed: 0,
          });
          subscriptionOfChannel.set(channel.id, id);
        }
      }
    }
    describeConnection();
  },
  onUnadvertise(channelId) {
    if (replayBar.channelId === channelId) {
      replayBar.setStateChannel(null);
      for (const { chart } of charts.values()) chart.setTimeOrigin(null);
    }
    view.channels = client.channels.size;
    const id = subscriptionOfChannel.get(channelId);
    if (id !== undefined) {
      subscriptions.delete(id);
      subscriptionOfChannel.delete(channelId);
    }
    describeConnection();
  },
  onStatus(status) {
    const line = `bridge: ${status.message}`;
    if (status.level >= 2) reportError(line);
    else document.getElementById("server-status").textContent = line;
  },
  onMessage(subscriptionId, receiveTimeNs, payload) {
    const subscription = subscriptions.get(subscriptionId);
    if (!subscription) return; // unsubscribed meanwhile
    if (subscription.newestOnly) {
      // Decoded when the 3-D view next draws, the newest only: each update
      // replaces the same entities, and decoding costs the page more than
      // a plot (a paced 3-D view draws every few seconds on a slow machine).
      newestPending.set(subscriptionId, { payload, receiveTimeNs });
      view.messages[subscription.topic] = (view.messages[subscription.topic] ?? 0) + 1;
      return;
    }
    handleMessage(subscription, receiveTimeNs, payload);
  },
  onProtocolError(text) {
    reportError(text);
  },
});

const newestPending = new Map(); // subscription id -> the newest payload of a newestOnly topic
function takeNewestPending() {
  for (const [id, { payload, receiveTimeNs }] of newestPending) {
    const subscription = subscriptions.get(id);
    if (subscription) handleMessage(subscription, receiveTimeNs, payload, false);
  }
  newestPending.clear();
}

function handleMessage(subscription, receiveTimeNs, payload, count = true) {
  let message;
  try {
    message = subscription.reader.readMessage(payload);
  } catch (e) {
    if (subscription.failed++ === 0) reportError(`${subscription.topic}: cannot decode: ${e.message}`);
    return;
  }
  try {
    subscription.handler(message, receiveTimeNs);
  } catch (e) {
    if (subscription.failed++ === 0) reportError(`${subscription.topic}: cannot show: ${e.message}`);
    return;
  }
  if (count) view.messages[subscription.topic] = (view.messages[subscription.topic] ?? 0) + 1;
}
view.client = client;
const replayBar = new ReplayBar(document.getElementById("replay"), client, { onSeek: replaySought, reportError });
Object.defineProperty(view, "replay", {
  get: () => {
    const s = replayBar.state;
    const shown = document.querySelector("[data-replay=time]").dataset.positionS;
    return {
      ...(s ? { ...s, controlStampNs: String(s.controlStampNs), startNs: String(s.startNs), startS: Number(s.startNs) / 1e9 } : {}),
      shownPositionS: shown === undefined ? null : Number(shown), // what the timeline says, as drawn
      states: replayBar.states,
      controls: replayBar.sentControls,
      canPublish: replayBar.canPublish,
      visible: !replayBar.root.hidden,
    };
  },
});
view.replayControl = (command, value) => replayBar.send(command, value);
/// For tests: where the strings, the force arrows and hx_world's objects are drawn now, in canvas pixels.
view.project = () =>
  scene ? { strings: scene.projectLines("/strings"), arrows: scene.projectArrows("/wrench"), cubes: scene.projectCubes("world/objects") } : null;
/// For tests: the oldest and the newest sample of each chart, s (its header.stamp_ns).
view.chartOldest = () => Object.fromEntries([...charts.values()].map((e) => [`${e.kind}/${e.name}`, e.chart.count > 0 ? e.chart.oldestTime() : null]));
view.chartNewest = () => Object.fromEntries([...charts.values()].map((e) => [`${e.kind}/${e.name}`, e.chart.count > 0 ? e.chart.newestTime() : null]));

// ---- drawing ---------------------------------------------------------------------

let lastSceneMs = -Infinity;
let sceneIntervalMs = SCENE_MIN_INTERVAL_MS;
let lastStatusMs = -Infinity;
// The 3-D view yields to the plots when drawing it is slow (software WebGL
// on a loaded machine: 100-300 ms a frame, and the cost lands on the
// frames after it): every half second, fewer than 30 page frames a second
// doubles the 3-D view's interval (up to 4 s), more than 40 shortens it back
// toward SCENE_MIN_INTERVAL_MS (a GPU draws it at that rate).
let paceStartMs = -1;
let paceFrames = 0;
function pace(nowMs) {
  if (paceStartMs < 0) paceStartMs = nowMs;
  ++paceFrames;
  if (nowMs - paceStartMs < 500) return;
  const fps = (paceFrames * 1000) / (nowMs - paceStartMs);
  if (fps < 30) sceneIntervalMs = Math.min(4000, sceneIntervalMs * 2);
  else if (fps > 40) sceneIntervalMs = Math.max(SCENE_MIN_INTERVAL_MS, sceneIntervalMs / 1.5);
  view.sceneIntervalMs = sceneIntervalMs;
  paceStartMs = nowMs;
  paceFrames = 0;
}

function animate(nowMs) {
  ++view.animationFrames;
  pace(nowMs);
  let plotted = false;
  for (const { chart } of charts.values()) plotted = chart.draw() || plotted;
  if (plotted) ++view.plotFrames;
  if (scene && !view.frozen && nowMs - lastSceneMs >= sceneIntervalMs) {
    takeNewestPending();
    try {
      const startMs = performance.now();
      if (scene.render(startMs)) {
        lastSceneMs = nowMs;
        ++view.sceneRenders;
      }
    } catch (e) {
      reportError(`3-D view: ${e.message}`);
      scene = null;
    }
    view.sceneEntities = scene ? scene.entityCount : 0;
  }
  if (nowMs - lastStatusMs >= STATUS_INTERVAL_MS) {
    lastStatusMs = nowMs;
    view.statusRows = statusTable.render();
    view.statusComponents = statusTable.rows().map((r) => r.name);
    updatePresets();
    showChartsFor(view.preset);
  }
  requestAnimationFrame(animate);
}
requestAnimationFrame(animate);

document.getElementById("fit").addEventListener("click", () => {
  if (scene) scene.setPreset(view.preset);
});
