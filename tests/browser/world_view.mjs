// hx_world's moving objects in the live view and in Foxglove's path, between
// real processes: tests/browser/world_view_test.cc starts hx bridge and
// hx_view on a scene with a table and one movable box 0.46 m above where it
// comes to rest, then runs:
//
//   node world_view.mjs --url http://127.0.0.1:PORT/ [--object box]
//        [--screenshots PREFIX] [--result FILE] [--chromium /usr/bin/chromium] [--timeout-s 60]
//
// It prints READY once the page draws the scene (the driver then starts
// hx_world, the box falls at the test's gravity of 0.1 m/s^2) and LANDED once
// the box rests and the page drew it there (the driver then stops hx_world).
// Beside the page, one Foxglove client (tests/bridge_client/foxglove_session.mjs,
// @foxglove/ws-protocol) reads hx/world/objects (every step, 1 kHz) and
// hx/view/live (hx_view's foxglove.SceneUpdate) through the same bridge.
// It fails (exit 1, one line per failure) unless:
//  1. in the page (Debian's chromium, headless, software WebGL), from the
//     pixels of a screenshot of the 3-D canvas (the view held still, what
//     the page lays over the canvas hidden; browser.mjs, frozenView), at two
//     renders: the first one drawing the box at a pose the client has heard
//     of (high, falling) and one after it landed, whose projections are
//     apart:
//     - the cube the page draws is at a pose hx_world published (its centre
//       within 1e-9 m of a hx/world/objects sample received, or between two
//       received samples around steps the client did not get);
//     - inside its projection (the hull of its 8 projected corners, shrunk to
//       60 % about its centre) 80 % of the sampled pixels have the objects'
//       light blue, and at the other render's projection at most 5 %;
//     - no solid patch of light blue (a pixel and its 8 neighbours) lies
//       more than 3 px outside the box's projected bounds: it is drawn where
//       it is and nowhere else;
//  2. once hx_world has stopped, the page draws the box grey at a pose of
//     hx_world's last 0.1 s: 80 % grey (no channel 30 above another)
//     inside its projection, no solid patch of light blue anywhere;
//  3. in Foxglove's path, every hx/view/live update from the first that
//     carries "world/objects" until hx_world stops carries it, in frame
//     world, one cube labelled with the box's name, metadata live "true",
//     at a pose hx_world published: of those after the client's first
//     hx/world/objects sample, 90 % within 1e-9 m and 1e-9 (quaternion,
//     normalised) of a received sample, the others between two received
//     samples around steps the client did not get; the updates are hx_view's
//     30 Hz (the median interval of their stamps within 10 % of 33.3 ms),
//     none lost on the way (received >= 90 % of those stamped), and the pose
//     is updated (the cube's height changes from one update to the next in
//     3/4 of them while the box falls); after hx_world stops, an update says
//     live "false" with the cube grey at a pose of hx_world's last 0.1 s;
//  4. no console error, page error, failed request or HTTP error.
import { writeFileSync } from "node:fs";
import { parseArgs } from "node:util";

import { collect, connect, waitFor } from "../bridge_client/foxglove_session.mjs";
import { frozenView, openBrowser, pixelAt, waitInPage } from "./browser.mjs";

const { values: args } = parseArgs({
  options: {
    url: { type: "string" },
    object: { type: "string", default: "box" },
    screenshots: { type: "string" }, // PREFIX: the 3-D canvas at each render judged, PREFIX_{falling,landed,silent}.png
    result: { type: "string" },
    chromium: { type: "string", default: "/usr/bin/chromium" },
    "timeout-s": { type: "string", default: "60" },
  },
});
if (!args.url) {
  console.error("usage: node world_view.mjs --url http://127.0.0.1:PORT/ [...]");
  process.exit(2);
}
const VIEW_PERIOD_MS = 1000 / 30; // hx_view's --rate
const POSITION_MATCH_M = 1e-9;
const REST_SPEED_MPS = 1e-3; // the box is at rest below this for REST_STEPS steps
const REST_STEPS = 100;
const failures = [];
const result = { url: args.url };
const pageProblems = [];
const startMs = Date.now();
const log = (text) => console.log(`world_view: ${text}`);
const mark = (line) => console.log(`${line} (${((Date.now() - startMs) / 1e3).toFixed(1)} s)`);
const fail = (text) => {
  failures.push(text);
  console.log(`FAIL ${text}`);
};
const deadlineMs = Date.now() + Number(args["timeout-s"]) * 1000;
const left = () => Math.max(1000, deadlineMs - Date.now());

async function waitForPage(page, what, fn, argument = undefined) {
  const value = await waitInPage(page, fn, left(), argument);
  if (!value) fail(`timed out waiting for ${what}`);
  return value;
}

// The objects' light blue (hx_view: rgba(0.35, 0.72, 0.95, 0.9)) lit by the
// view's lights, whatever the face, over the table or the background (drawn:
// rgb(43, 92, 124) at the median falling, rgb(52, 98, 127) on the table):
// blue and green well above red, red not zero. The world axes' z (unlit,
// rgb(0, 0, 255) to rgb(0, 204, 255): no red), the grid (grey), the table
// (brown) and the platform's frame (amber) are none of it.
const isObjectBlue = (p) => p[0] >= 20 && p[2] >= 80 && p[2] - p[0] >= 40 && p[1] - p[0] >= 25;
// hx_view's silent grey (rgba(0.5, 0.5, 0.5, 0.6)) over the table or the
// background: no channel 30 above another, brighter than the background.
const isSilentGrey = (p) => Math.max(...p) - Math.min(...p) < 30 && p[1] > 50;

// ---- geometry of a projected cube ---------------------------------------------

/// The convex hull of 2-D points (monotone chain), counter-clockwise in y-down pixels.
function hull(points) {
  const p = points.filter((q) => q).map((q) => [q[0], q[1]]).sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const half = (list) => {
    const h = [];
    for (const q of list) {
      while (h.length >= 2 && cross(h[h.length - 2], h[h.length - 1], q) <= 0) h.pop();
      h.push(q);
    }
    return h.slice(0, -1);
  };
  return [...half(p), ...half([...p].reverse())];
}

function insideHull(h, x, y) {
  for (let i = 0; i < h.length; ++i) {
    const a = h[i];
    const b = h[(i + 1) % h.length];
    if ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) < 0) return false;
  }
  return h.length >= 3;
}

/// A cube's projection: its hull shrunk to `scale` about its projected centre, and its bounds.
function footprint(cube, scale = 0.6) {
  const c = cube.centre;
  const shrunk = hull(cube.corners).map(([x, y]) => [c[0] + scale * (x - c[0]), c[1] + scale * (y - c[1])]);
  const xs = cube.corners.map((q) => q[0]);
  const ys = cube.corners.map((q) => q[1]);
  return { hull: shrunk, min: [Math.min(...xs), Math.min(...ys)], max: [Math.max(...xs), Math.max(...ys)] };
}

/// The share of the pixels inside a footprint (every 2 px) that pass
/// `accept`, and their median colour (each channel's median).
function shareInside(pixels, f, accept) {
  let inside = 0;
  let passing = 0;
  const channels = [[], [], []];
  for (let y = Math.floor(f.min[1]); y <= f.max[1]; y += 2)
    for (let x = Math.floor(f.min[0]); x <= f.max[0]; x += 2) {
      if (!insideHull(f.hull, x, y)) continue;
      const p = pixelAt(pixels, x, y);
      if (!p) continue;
      ++inside;
      if (accept(p)) ++passing;
      p.forEach((v, i) => channels[i].push(v));
    }
  const median = channels.map((c) => c.sort((a, b) => a - b)[c.length >> 1]);
  return { inside, share: inside > 0 ? passing / inside : 0, median };
}

/// The pixels of the whole canvas that pass `accept`: how many, and how many
/// lie farther than `slack` px outside the bounds f (all, without f) in a
/// solid patch: with their 8 neighbours passing too. A drawn box is solid;
/// a line 1 px wide is not (the world axes' z is light blue too, rgb(0, 195,
/// 255), and where the platform frame's amber line crosses it a pixel or two
/// blend into the objects' colour).
function pixelsOutside(pixels, f, accept, slack = 3) {
  const passes = (x, y) => {
    const p = pixelAt(pixels, x, y);
    return p !== null && accept(p);
  };
  let count = 0;
  let outside = 0;
  let where = null; // the bounds of the solid ones outside, for the log
  for (let y = 0; y < pixels.height; ++y)
    for (let x = 0; x < pixels.width; ++x) {
      if (!passes(x, y)) continue;
      ++count;
      if (f && x >= f.min[0] - slack && x <= f.max[0] + slack && y >= f.min[1] - slack && y <= f.max[1] + slack) continue;
      let solid = true;
      for (let dy = -1; dy <= 1 && solid; ++dy) for (let dx = -1; dx <= 1 && solid; ++dx) solid = passes(x + dx, y + dy);
      if (!solid) continue;
      ++outside;
      where = where ? [Math.min(where[0], x), Math.min(where[1], y), Math.max(where[2], x), Math.max(where[3], y)] : [x, y, x, y];
    }
  return { count, outside, where };
}

const disjoint = (a, b, margin = 4) =>
  a.max[0] + margin < b.min[0] || b.max[0] + margin < a.min[0] || a.max[1] + margin < b.min[1] || b.max[1] + margin < a.min[1];

// ---- what hx_world published, and hx_view's updates (Foxglove's path) ----------

const world = []; // { step, position [3], orientation [4], speed } of the object, as received
const updates = []; // hx/view/live updates carrying world/objects: { stampMs, cubes, texts, live, frame }
let liveUpdates = 0; // hx/view/live updates received in all
let worldStopped = false;

function watchFoxglove(session) {
  const subscribed = new Set();
  const subscribe = (topic, onMessage) => {
    const channel = session.byTopic.get(topic);
    if (!channel || subscribed.has(topic)) return;
    subscribed.add(topic);
    collect(session, session.client.subscribe(channel.id), channel, onMessage, fail);
  };
  session.client.on("advertise", () => {
    subscribe("hx/world/objects", (m) => {
      const o = m.objects.find((x) => x.name === args.object);
      if (!o) return;
      const p = o.world_from_object.position;
      const q = o.world_from_object.orientation;
      const v = o.linear_velocity;
      world.push({ step: Number(m.step), position: [p.x, p.y, p.z], orientation: [q.x, q.y, q.z, q.w], speed: Math.hypot(v.x, v.y, v.z) });
    });
    subscribe("hx/view/live", (m) => {
      ++liveUpdates;
      const e = m.entities.find((x) => x.id === "world/objects");
      if (!e) return;
      const meta = Object.fromEntries(e.metadata.map((kv) => [kv.key, kv.value]));
      updates.push({
        stampMs: Number(e.timestamp.sec) * 1e3 + Number(e.timestamp.nsec) / 1e6,
        frame: e.frame_id,
        live: meta.live,
        worldStopped,
        texts: e.texts.map((t) => t.text),
        cubes: e.cubes.map((c) => ({
          position: [c.pose.position.x, c.pose.position.y, c.pose.position.z],
          orientation: [c.pose.orientation.x, c.pose.orientation.y, c.pose.orientation.z, c.pose.orientation.w],
          color: [c.color.r, c.color.g, c.color.b],
        })),
      });
    });
  });
}

const normalised = (q) => q.map((v) => v / Math.hypot(...q));
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/// The received world sample nearest `position`, and how far it is.
function nearestSample(position) {
  let best = null;
  for (const s of world) {
    const d = distance(s.position, position);
    if (!best || d < best.d) best = { d, sample: s };
  }
  return best;
}

/// Whether `position` lies on the segment between two received samples around
/// a gap (steps the client did not get): same x, y, z between theirs.
function betweenGapSamples(position) {
  for (let i = 1; i < world.length; ++i) {
    const [a, b] = [world[i - 1], world[i]];
    if (b.step - a.step < 2) continue;
    const lo = Math.min(a.position[2], b.position[2]);
    const hi = Math.max(a.position[2], b.position[2]);
    if (position[2] >= lo && position[2] <= hi && Math.hypot(position[0] - a.position[0], position[1] - a.position[1]) < 1e-6) return true;
  }
  return false;
}

/// Where `position` is on what hx_world published: "published" (within
/// POSITION_MATCH_M of a received sample), "between" (two received samples
/// around steps the client did not get), "before" (above the first sample
/// the client received: published before it subscribed), or null (off it).
function onTrajectory(position) {
  const near = nearestSample(position);
  if (near && near.d <= POSITION_MATCH_M) return { where: "published", near };
  if (betweenGapSamples(position)) return { where: "between", near };
  if (world.length > 0 && position[2] > world[0].position[2]) return { where: "before", near };
  return { where: null, near };
}

/// Whether `position` is a pose hx_world published in its last 100 steps
/// (0.1 s) before it stopped: where hx_view last heard of the box.
function lastPose(position) {
  const { where, near } = onTrajectory(position);
  return (where === "published" || where === "between") && near.sample.step >= world.at(-1).step - 100;
}

/// The step at which the box came to rest (REST_STEPS samples in a row below REST_SPEED_MPS, after moving), or null.
function restSample() {
  const moved = world.findIndex((s) => s.speed > 10 * REST_SPEED_MPS);
  if (moved < 0) return null;
  let run = 0;
  for (let i = moved; i < world.length; ++i) {
    run = world[i].speed < REST_SPEED_MPS ? run + 1 : 0;
    if (run >= REST_STEPS) return world[i];
  }
  return null;
}

// ---- the page ------------------------------------------------------------------

/// The page's drawn cube of the object and the canvas pixels of that render, when it draws one.
async function shot(page, canvas, name) {
  const savePath = args.screenshots ? `${args.screenshots}_${name}.png` : undefined;
  const { projected, pixels } = await frozenView(page, canvas, { canvasOnly: true, savePath });
  const cube = projected?.cubes?.[0];
  return cube ? { cube, pixels, footprint: footprint(cube) } : null;
}

/// Checks 1: the drawn cube at a published pose, its colour where it projects,
/// not at `other`'s projection, and nowhere else.
function judgeBlue(name, s, other) {
  const { where, near } = onTrajectory(s.cube.position);
  const inside = shareInside(s.pixels, s.footprint, isObjectBlue);
  const atOther = other ? shareInside(s.pixels, other.footprint, isObjectBlue) : null;
  const blue = pixelsOutside(s.pixels, s.footprint, isObjectBlue);
  const figures = {
    drawn_position_m: s.cube.position,
    on_trajectory: where,
    published_step: near?.sample.step,
    published_distance_m: near?.d,
    projected_bounds_px: [s.footprint.min.map(Math.round), s.footprint.max.map(Math.round)],
    blue_inside: inside,
    blue_at_other: atOther,
    blue_pixels: blue,
  };
  result[name] = figures;
  log(`${name}: drawn at z ${s.cube.position[2].toFixed(4)} m (${where}: nearest sample step ${near?.sample.step}, ` +
      `${near?.d.toExponential(1)} m away), bounds ${JSON.stringify(figures.projected_bounds_px)} px, ` +
      `light blue at ${(100 * inside.share).toFixed(0)} % of ${inside.inside} points inside (median rgb(${inside.median}))` +
      (atOther ? `, ${(100 * atOther.share).toFixed(0)} % of ${atOther.inside} at the other render's place` : "") +
      `; ${blue.count} light-blue pixels, ${blue.outside} in a solid patch outside its bounds` +
      (blue.where ? ` (within ${JSON.stringify(blue.where)})` : ""));
  if (where !== "published" && where !== "between")
    fail(`${name}: the page draws the box at ${JSON.stringify(s.cube.position)}, ${near?.d} m from the poses hx_world published (${where})`);
  if (inside.inside < 20 || inside.share < 0.8) fail(`${name}: the box's light blue covers ${(100 * inside.share).toFixed(0)} % of its projection (< 80 %)`);
  if (atOther && atOther.share > 0.05) fail(`${name}: light blue at ${(100 * atOther.share).toFixed(0)} % of the other render's projection (> 5 %)`);
  if (blue.outside > 0) fail(`${name}: light blue outside the box's projected bounds (${blue.outside} pixels in solid patches)`);
}

// ---- Foxglove's path -----------------------------------------------------------

/// Checks 3 on the hx/view/live updates received.
function judgeUpdates() {
  const running = updates.filter((u) => !u.worldStopped);
  const f = (result.foxglove = { live_updates: liveUpdates, object_updates: running.length, world_samples: world.length });
  if (running.length < 10) {
    fail(`only ${running.length} hx/view/live updates carried world/objects while hx_world ran`);
    return;
  }
  let exact = 0;
  let between = 0;
  let before = 0;
  let malformed = 0;
  const offExamples = []; // the first few updates off hx_world's poses, for the result file
  for (const u of running) {
    if (u.frame !== "world" || u.live !== "true" || u.cubes.length !== 1 || !u.texts.includes(args.object)) {
      if (malformed++ === 0) fail(`an hx/view/live world/objects entity is ${JSON.stringify(u)}`);
      continue;
    }
    const c = u.cubes[0];
    const { where, near } = onTrajectory(c.position);
    // hx_view normalises the quaternion (hx::to_isometry); Bullet's is single precision.
    const q = near ? normalised(near.sample.orientation) : null;
    const dq = q ? Math.min(...[1, -1].map((s) => Math.hypot(...q.map((v, i) => v - s * c.orientation[i])))) : Infinity;
    if (where === "published" && dq <= 1e-9) ++exact;
    else if (where === "between") ++between;
    else if (where === "before") ++before;
    else if (offExamples.length < 5) offExamples.push({ position: c.position, orientation: c.orientation, where, nearest: near });
  }
  const judged = running.length - before - malformed;
  const intervals = running.slice(1).map((u, i) => u.stampMs - running[i].stampMs).sort((a, b) => a - b);
  const medianMs = intervals[Math.floor(intervals.length / 2)];
  const spanMs = running.at(-1).stampMs - running[0].stampMs;
  const stamped = Math.round(spanMs / VIEW_PERIOD_MS) + 1;
  const rest = restSample();
  const falling = running.filter((u) => !rest || u.cubes[0]?.position[2] > rest.position[2] + 1e-4);
  const changed = falling.slice(1).filter((u, i) => u.cubes[0]?.position[2] !== falling[i].cubes[0]?.position[2]).length;
  Object.assign(f, {
    before_first_sample: before,
    at_published_pose: exact,
    between_received_samples: between,
    median_interval_ms: medianMs,
    span_ms: spanMs,
    stamped,
    off_examples: offExamples,
    falling_updates: falling.length,
    height_changed: changed,
  });
  log(`Foxglove: ${running.length} hx/view/live updates with world/objects while hx_world ran (${liveUpdates} in all), ` +
      `${before} before the client's first hx/world/objects sample; of the others ${exact} at a pose hx_world published, ` +
      `${between} between two received samples; stamps every ` +
      `${medianMs.toFixed(1)} ms (median), ${running.length} received of ${stamped} stamped over ${(spanMs / 1e3).toFixed(2)} s; ` +
      `height changed in ${changed} of ${falling.length - 1} while falling; ${world.length} hx/world/objects samples`);
  if (judged < 10 || exact < 0.9 * judged || exact + between < judged)
    fail(`of ${judged} hx/view/live updates, ${exact} carry the box at a pose hx_world published (< 90 %?) and ` +
         `${judged - exact - between} off its poses`);
  if (!(Math.abs(medianMs - VIEW_PERIOD_MS) <= 0.1 * VIEW_PERIOD_MS)) fail(`hx/view/live stamped every ${medianMs} ms (median), not 33.3 ms (30 Hz)`);
  if (running.length < 0.9 * stamped) fail(`${running.length} hx/view/live updates received of ${stamped} stamped (< 90 %)`);
  if (falling.length < 10 || changed < 0.75 * (falling.length - 1))
    fail(`the cube's height changed in ${changed} of ${falling.length - 1} updates while the box fell (< 3/4)`);

  const silent = updates.find((u) => u.worldStopped && u.live === "false");
  f.silent = silent ? { color: silent.cubes[0]?.color, position: silent.cubes[0]?.position } : null;
  if (!silent) fail("no hx/view/live update said live false after hx_world stopped");
  else if (!silent.cubes[0] || !lastPose(silent.cubes[0].position) || !silent.cubes[0].color.every((v) => Math.abs(v - 0.5) < 1e-6))
    fail(`after hx_world stopped the cube is ${JSON.stringify(silent.cubes[0])}, not grey at a pose of hx_world's last 0.1 s`);
}

// ---- the run -------------------------------------------------------------------

const wsUrl = args.url.replace(/^http:/, "ws:");
const session = connect(wsUrl, "Foxglove client", fail);
watchFoxglove(session);
const { browser, page } = await openBrowser(args.chromium, pageProblems);
try {
  await session.opened;
  const response = await page.goto(args.url, { waitUntil: "load", timeout: 30000 });
  if (!response || !response.ok()) fail(`GET ${args.url}: ${response ? response.status() : "no response"}`);
  await waitForPage(page, "the connection to the bridge", () => window.hxView?.connected);
  await waitForPage(page, "the scene from hx_view, drawn", () => window.hxView.sceneEntities > 0 && window.hxView.sceneRenders > 1);
  const canvas = await page.$("#scene");
  mark("READY");

  // The first render that draws the box at a pose the client heard of (the
  // bridge advertises hx/world/objects some 100 ms after hx_world starts):
  // high up, falling slowly.
  if (!(await waitFor(() => world.length > 0, left()))) fail("no hx/world/objects sample through the bridge");
  await waitForPage(page, "a render with hx_world's box", (z) => {
    const cube = window.hxView.project()?.cubes?.[0];
    return cube && cube.position[2] <= z;
  }, world[0]?.position[2]);
  const high = await shot(page, canvas, "falling");
  mark("first render of the box");

  // At rest on the table, and the page drawing it there.
  if (!(await waitFor(() => restSample() !== null, left()))) fail("the box never came to rest in hx/world/objects");
  const rest = restSample();
  const landed = rest && (await waitForPage(page, "a render with the box at rest", (z) => {
    const cube = window.hxView.project()?.cubes?.[0];
    return cube && Math.abs(cube.position[2] - z) < 1e-4;
  }, rest.position[2])) ? await shot(page, canvas, "landed") : null;
  if (high && landed) {
    result.apart = disjoint(high.footprint, landed.footprint);
    if (!result.apart) fail("the page's first render of the box came too late: its projection overlaps the resting box's");
    judgeBlue("falling", high, landed);
    judgeBlue("landed", landed, high);
  } else fail("no render of the box falling and at rest to compare");

  // hx_world stops: the page draws it grey where it was last published.
  worldStopped = true;
  mark("LANDED");
  const greyed = await waitForPage(page, "a render with the box grey", () => {
    const c = window.hxView.project()?.cubes?.[0]?.color;
    return c && Math.abs(c[0] - 0.5) < 0.01 && Math.abs(c[2] - 0.5) < 0.01;
  });
  await waitFor(() => updates.some((u) => u.worldStopped && u.live === "false"), left());
  const silent = greyed ? await shot(page, canvas, "silent") : null;
  if (silent) {
    const grey = shareInside(silent.pixels, silent.footprint, isSilentGrey);
    const blue = pixelsOutside(silent.pixels, null, isObjectBlue);
    result.silent_page = { grey_inside: grey, blue_pixels: blue, drawn_position_m: silent.cube.position };
    log(`hx_world stopped: grey at ${(100 * grey.share).toFixed(0)} % of ${grey.inside} points inside (median rgb(${grey.median})), ` +
        `${blue.count} light-blue pixels, ${blue.outside} in solid patches`);
    if (!lastPose(silent.cube.position)) fail(`the grey box is drawn at ${JSON.stringify(silent.cube.position)}, not at a pose of hx_world's last 0.1 s`);
    if (grey.share < 0.8) fail(`the silent box's grey covers ${(100 * grey.share).toFixed(0)} % of its projection (< 80 %)`);
    if (blue.outside > 0) fail(`light blue once hx_world stopped (${blue.outside} pixels in solid patches)`);
  }
  judgeUpdates();

  const pageView = await page.evaluate(() => ({ errors: window.hxView.errors, messages: window.hxView.errorMessages }));
  for (const problem of pageProblems) fail(problem);
  if (pageView.errors > 0) fail(`the page reported ${pageView.errors} errors: ${pageView.messages.join("; ")}`);
} catch (e) {
  fail(`${e.stack ?? e}`);
} finally {
  await browser.close();
  session.client.close();
}

result.failures = failures;
if (args.result) writeFileSync(args.result, JSON.stringify(result, null, 2));
if (failures.length > 0) {
  console.log(`world_view: ${failures.length} failures`);
  process.exit(1);
}
log(`all checks passed in ${((Date.now() - startMs) / 1e3).toFixed(1)} s`);
