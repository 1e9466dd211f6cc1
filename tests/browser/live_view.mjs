// The live view page (web/) in a real browser: Debian's chromium, headless,
// driven by puppeteer-core (which downloads no browser), against hx bridge
// serving a running lab. tests/browser/live_view_test.cc starts the lab and
// the bridge, then runs:
//
//   node live_view.mjs --url http://127.0.0.1:PORT/ --components a,b,c
//        [--screenshot FILE] [--result FILE] [--chromium /usr/bin/chromium]
//        [--measure-s 3] [--timeout-s 150] [--min-fps 20] [--expect-scene]
//        [--expect-force]
//
// It checks, and fails (exit 1, one line per failure) unless:
//  1. the page loads and runs with no console error, no page error, no failed
//     request and no HTTP error;
//  2. it connects, and hx/cable/a/state and hx/glove/right/state arrive decoded
//     (8 finite tensions, 5 bends in [0, 1]), each device in a chart of its own;
//  3. the plots redraw at >= --min-fps frames/s over --measure-s seconds
//     (window.hxView.plotFrames against the page's own clock; the best of
//     up to three windows, for a loaded machine);
//  4. the 3-D canvas is drawn: its pixels, read back from a screenshot of
//     the canvas element, differ from the clear colour (grid and axes at
//     least; with --expect-scene also the hx_view entities);
//  5. the status table lists every component of --components;
//  6. with --expect-scene, at the default view (the devices' workspace):
//     every string of platform a shows its tension colour where it projects
//     (the page gives the projected points, window.hxView.project(); the
//     pixels come from a screenshot): along 5 of 15 points of each at least,
//     90 of the 120 in all; the default preset is the workspace, the legend's
//     Tmin < Tmax;
//  7. with --expect-force, once the scene asks platform a for a force
//     (hx/cable/a/wrench_request, >= 0.05 N), its arrow is drawn pink where
//     it projects;
//  8. with --expect-scene, the presets: the whole scene (where check 4 is
//     made), following hand right (the plots then show glove right's alone);
// and saves a screenshot of the whole page at the default view (--screenshot).
import { writeFileSync } from "node:fs";
import { parseArgs } from "node:util";

import { describeArrow, describeStrings, elementPixels, judgeDevices, measureDevices, openBrowser } from "./browser.mjs";

const { values: args } = parseArgs({
  options: {
    url: { type: "string" },
    components: { type: "string", default: "" },
    screenshot: { type: "string" },
    result: { type: "string" },
    chromium: { type: "string", default: "/usr/bin/chromium" },
    "measure-s": { type: "string", default: "3" },
    "timeout-s": { type: "string", default: "150" },
    "min-fps": { type: "string", default: "20" },
    "expect-scene": { type: "boolean", default: false },
    "expect-force": { type: "boolean", default: false },
    background: { type: "string", default: "1b1f24" }, // SceneView's clear colour (web/src/scene_view.js)
  },
});
if (!args.url) {
  console.error("usage: node live_view.mjs --url http://127.0.0.1:PORT/ --components a,b,c [...]");
  process.exit(2);
}
const components = args.components.split(",").filter((c) => c);
const measureS = Number(args["measure-s"]);
const deadlineMs = Date.now() + Number(args["timeout-s"]) * 1000;
const minFps = Number(args["min-fps"]);

const failures = [];
const result = { url: args.url };
const pageProblems = []; // console errors, page errors, failed requests, HTTP errors
const log = (text) => console.log(`live_view: ${text}`);
const fail = (text) => {
  failures.push(text);
  console.log(`FAIL ${text}`);
};

/// Polls fn(argument) (evaluated in the page) until it returns a truthy value or the deadline passes.
async function waitInPage(page, what, fn, limitMs = deadlineMs - Date.now(), argument = undefined) {
  const end = Math.min(deadlineMs, Date.now() + limitMs);
  for (;;) {
    const value = await page.evaluate(fn, argument).catch(() => undefined);
    if (value) return value;
    if (Date.now() > end) {
      fail(`timed out waiting for ${what}`);
      return undefined;
    }
    await new Promise((r) => setTimeout(r, 250));
  }
}

const { browser, page } = await openBrowser(args.chromium, pageProblems);
try {
  const loadStart = Date.now();
  const response = await page.goto(args.url, { waitUntil: "load", timeout: 30000 });
  if (!response || !response.ok()) fail(`GET ${args.url}: ${response ? response.status() : "no response"}`);
  result.load_ms = Date.now() - loadStart;
  log(`page loaded in ${result.load_ms} ms`);

  // 2. Connected, and the two device states decoded.
  if (await waitInPage(page, "the connection to the bridge", () => window.hxView?.connected, 30000)) log("connected");
  const states = await waitInPage(page, "hx/cable/a/state and hx/glove/right/state", () => {
    const v = window.hxView;
    return v.tensions && v.bends ? { tensions: v.tensions, bends: v.bends } : null;
  });
  if (states) {
    result.tensions = states.tensions;
    result.bends = states.bends;
    if (states.tensions.length !== 8 || !states.tensions.every(Number.isFinite))
      fail(`tensions not 8 finite values: ${JSON.stringify(states.tensions)}`);
    if (states.bends.length !== 5 || !states.bends.every((b) => Number.isFinite(b) && b >= 0 && b <= 1))
      fail(`bends not 5 values in [0, 1]: ${JSON.stringify(states.bends)}`);
  }
  // One chart per device, named after it (the lab's one platform and glove).
  result.charts = await page.evaluate(() => window.hxView.charts);
  for (const chart of ["platform/a", "glove/right"])
    if (!result.charts.includes(chart)) fail(`no chart for ${chart}: ${JSON.stringify(result.charts)}`);

  // 5. Every component in the status table (statuses come at 1 Hz; the lab's
  // last node starts a few seconds after the first).
  const rows = await waitInPage(page, `the status table to list ${components.join(", ")}`, (wanted) => {
    const names = [...document.querySelectorAll("#status tbody tr")].map((tr) => tr.dataset.component);
    return wanted.every((c) => names.includes(c)) ? names : null;
  }, undefined, components);
  if (rows) {
    result.status_rows = await page.evaluate(() =>
      [...document.querySelectorAll("#status tbody tr")].map((tr) => [...tr.cells].slice(0, 5).map((td) => td.textContent)));
    log(`status table: ${result.status_rows.map((r) => `${r[0]} ${r[3]} ${r[4]} Hz`).join(", ")}`);
  } else {
    result.status_rows = await page.evaluate(() => window.hxView.statusComponents);
    fail(`status table lists ${JSON.stringify(result.status_rows)}, wanted every one of ${JSON.stringify(components)}`);
  }

  // 3. Plot redraws per second, over measureS seconds of the page's clock,
  // after 2 s to settle; on a loaded machine up to three windows, the best counts.
  await new Promise((r) => setTimeout(r, 2000));
  result.windows = [];
  for (let window = 0; window < 3; ++window) {
    const measured = await page.evaluate(async (seconds) => {
      const v = window.hxView;
      const t0 = performance.now();
      const a0 = v.animationFrames;
      const f0 = v.plotFrames;
      const m0 = v.messages["hx/cable/a/state"] ?? 0;
      const g0 = v.messages["hx/glove/right/state"] ?? 0;
      const r0 = v.sceneRenders;
      await new Promise((r) => setTimeout(r, seconds * 1000));
      const s = (performance.now() - t0) / 1000;
      return {
        seconds: s,
        plot_fps: (v.plotFrames - f0) / s,
        animation_fps: (v.animationFrames - a0) / s,
        cable_state_hz: ((v.messages["hx/cable/a/state"] ?? 0) - m0) / s,
        glove_state_hz: ((v.messages["hx/glove/right/state"] ?? 0) - g0) / s,
        scene_renders_per_s: (v.sceneRenders - r0) / s,
      };
    }, measureS);
    result.windows.push(measured);
    log(`plots ${measured.plot_fps.toFixed(1)} frames/s over ${measured.seconds.toFixed(2)} s ` +
        `(animation frames ${measured.animation_fps.toFixed(1)}/s); hx/cable/a/state ${measured.cable_state_hz.toFixed(1)} Hz ` +
        `(maxRateHz 60), hx/glove/right/state ${measured.glove_state_hz.toFixed(1)} Hz, 3-D renders ${measured.scene_renders_per_s.toFixed(1)}/s`);
    if (measured.plot_fps >= minFps) break;
  }
  Object.assign(result, result.windows.reduce((best, w) => (w.plot_fps > best.plot_fps ? w : best)));
  if (!(result.plot_fps >= minFps))
    fail(`plots redrawn at ${result.plot_fps.toFixed(1)} frames/s at best over ${result.windows.length} windows (< ${minFps})`);

  // 6, 7. The devices at the default view: the strings and the force's arrow
  // where the page says they project, in the pixels of a screenshot.
  if (args["expect-scene"])
    await waitInPage(page, "scene entities from hx_view", () => window.hxView.sceneEntities > 0, 30000);
  const canvas = await page.$("#scene");
  if (args["expect-scene"]) await checkDevices(page, canvas);
  if (args.screenshot) {
    await page.screenshot({ path: args.screenshot });
    log(`screenshot ${args.screenshot} (the default view)`);
  }

  // 8. The presets: the whole scene, then following the hand (whose glove's
  // chart is then the only one shown: the plots follow the device).
  if (args["expect-scene"]) await checkPresets(page);

  if (!args["expect-scene"]) await checkCanvas(page, canvas);

  // 1. No console error, page error, failed request or HTTP error, all along.
  const pageView = await page.evaluate(() => ({ errors: window.hxView.errors, messages: window.hxView.errorMessages }));
  result.page_errors = pageView.errors;
  for (const problem of pageProblems) fail(problem);
  if (pageView.errors > 0) fail(`the page reported ${pageView.errors} errors: ${pageView.messages.join("; ")}`);
} catch (e) {
  fail(`${e.stack ?? e}`);
} finally {
  await browser.close();
}

async function checkCanvas(page, canvas) {
  // 4. The 3-D canvas drawn: a screenshot of the canvas element, decoded by
  // the browser into pixels, against the clear colour (with --expect-scene at
  // the whole scene's view: the workspace's may be meshes from edge to edge).
  await new Promise((r) => setTimeout(r, 300));
  const background = [0, 2, 4].map((i) => parseInt(args.background.slice(i, i + 2), 16));
  const { width, height, rgba } = await elementPixels(page, canvas);
  let differing = 0;
  let clear = 0;
  for (let i = 0; i < rgba.length; i += 4) {
    const d = Math.abs(rgba[i] - background[0]) + Math.abs(rgba[i + 1] - background[1]) + Math.abs(rgba[i + 2] - background[2]);
    if (d > 40) ++differing;
    else if (d <= 6) ++clear;
  }
  const total = rgba.length / 4;
  const pixels = { width, height, differing_fraction: differing / total, clear_fraction: clear / total };
  result.canvas = pixels;
  result.scene_entities = await page.evaluate(() => window.hxView.sceneEntities);
  log(`3-D canvas ${pixels.width}x${pixels.height}: ${(100 * pixels.differing_fraction).toFixed(2)} % of pixels differ from the clear colour ` +
      `(${(100 * pixels.clear_fraction).toFixed(1)} % clear colour); ${result.scene_entities} scene entities`);
  if (pixels.clear_fraction < 0.05) fail("the 3-D canvas does not show its clear colour: WebGL did not draw");
  if (pixels.differing_fraction < 0.002) fail("the 3-D canvas shows nothing but its clear colour");
}

async function checkDevices(page, canvas) {
  const view = await waitInPage(page, "platform a's strings and the legend", () => {
    const v = window.hxView;
    const projected = v.project();
    const strings = projected?.strings.find((e) => e.id === "platform_a/strings");
    return strings && strings.lines.length === 8 && v.legend ? { preset: v.preset, legend: v.legend } : null;
  }, 60000);
  if (!view) return;
  result.preset = view.preset;
  result.legend = view.legend;
  if (view.preset !== "workspace") fail(`the default view is '${view.preset}', not the workspace`);
  if (!(view.legend.min < view.legend.max)) fail(`the tension legend is ${JSON.stringify(view.legend)}`);
  if (args["expect-force"]) {
    const force = await waitInPage(page, "the scene to ask platform a for a force (>= 0.05 N)", () => {
      const f = window.hxView.wrenchOf.a;
      return f >= 0.05 && window.hxView.project().arrows.some((a) => a.id === "platform_a/wrench") ? f : null;
    }, 60000);
    if (force) log(`the scene asks platform a for ${force.toFixed(2)} N`);
  }
  const measured = await measureDevices(page, canvas, "a");
  result.strings = measured.strings;
  result.arrow = measured.arrow;
  log(`strings at the default view: ${describeStrings(measured)}`);
  if (measured.arrow) log(`the force's arrow: ${describeArrow(measured)}`);
  for (const problem of judgeDevices(measured, { arrow: args["expect-force"] })) fail(problem);
}

async function choose(page, preset) {
  const before = await page.evaluate(() => window.hxView.sceneRenders);
  await page.select("#preset", preset);
  return waitInPage(page, `a render at the preset ${preset}`, (n) => window.hxView.sceneRenders > n + 1, 30000, before);
}

async function checkPresets(page) {
  const presets = await waitInPage(page, "the presets of platform a and hand right",
    () => (window.hxView.presets.includes("hand:right") && window.hxView.presets.includes("platform:a") ? window.hxView.presets : null), 30000);
  if (!presets) return;
  result.presets = presets;
  log(`presets: ${presets.join(", ")}`);
  if (await choose(page, "scene")) await checkCanvas(page, await page.$("#scene"));
  if (await choose(page, "hand:right")) {
    await new Promise((r) => setTimeout(r, 700)); // the table's tick applies the choice to the plots
    const shown = await page.evaluate(() => window.hxView.shownCharts);
    result.charts_following_hand = shown;
    log(`following hand right, the plots shown: ${shown.join(", ")}`);
    if (shown.length !== 1 || shown[0] !== "glove/right") fail(`following hand right the page shows the charts ${JSON.stringify(shown)}, not glove/right's alone`);
  }
  await choose(page, "workspace");
}

result.failures = failures;
if (args.result) writeFileSync(args.result, JSON.stringify(result, null, 2));
if (failures.length > 0) {
  console.log(`live_view: ${failures.length} failures`);
  process.exit(1);
}
log("all checks passed");
