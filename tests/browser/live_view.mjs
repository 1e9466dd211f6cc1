// The live view page (web/) in a real browser: Debian's chromium, headless,
// driven by puppeteer-core (which downloads no browser), against hx bridge
// serving a running lab. tests/browser/live_view_test.cc starts the lab and
// the bridge, then runs:
//
//   node live_view.mjs --url http://127.0.0.1:PORT/ --components a,b,c
//        [--screenshot FILE] [--result FILE] [--chromium /usr/bin/chromium]
//        [--measure-s 3] [--timeout-s 150] [--min-fps 20] [--expect-scene]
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
// and saves a screenshot of the whole page (--screenshot).
import { writeFileSync } from "node:fs";
import { parseArgs } from "node:util";

import puppeteer from "puppeteer-core";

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

const browser = await puppeteer.launch({
  executablePath: args.chromium,
  headless: true,
  args: [
    ...(process.getuid?.() === 0 ? ["--no-sandbox"] : []),
    // No GPU here: WebGL on SwiftShader through ANGLE, and the page composited
    // and its 2-D canvases drawn in software (with SwiftShader compositing,
    // Chromium reached 12 frames/s on this page on a loaded 2-core machine,
    // 60 with these two flags).
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-gpu-compositing",
    "--disable-accelerated-2d-canvas",
    "--window-size=1280,720",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-background-networking",
    "--disable-component-update",
  ],
  defaultViewport: { width: 1280, height: 720 },
  protocolTimeout: 60000,
});
try {
  const page = await browser.newPage();
  page.on("console", (message) => {
    if (message.type() === "error") pageProblems.push(`console error: ${message.text()}`);
  });
  page.on("pageerror", (error) => pageProblems.push(`page error: ${error.message}`));
  page.on("requestfailed", (request) => pageProblems.push(`request failed: ${request.url()} (${request.failure()?.errorText})`));
  page.on("response", (response) => {
    if (response.status() >= 400) pageProblems.push(`HTTP ${response.status()}: ${response.url()}`);
  });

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

  // 4. The 3-D canvas drawn: a screenshot of the canvas element, decoded by the
  // browser into pixels, against the clear colour.
  if (args["expect-scene"])
    await waitInPage(page, "scene entities from hx_view", () => window.hxView.sceneEntities > 0, 30000);
  await new Promise((r) => setTimeout(r, 300));
  const canvas = await page.$("#scene");
  const png = await canvas.screenshot({ encoding: "base64" });
  const background = [0, 2, 4].map((i) => parseInt(args.background.slice(i, i + 2), 16));
  const pixels = await page.evaluate(async (data, bg) => {
    const image = new Image();
    image.src = `data:image/png;base64,${data}`;
    await image.decode();
    const c = document.createElement("canvas");
    c.width = image.width;
    c.height = image.height;
    const g = c.getContext("2d");
    g.drawImage(image, 0, 0);
    const rgba = g.getImageData(0, 0, c.width, c.height).data;
    let differing = 0;
    let clear = 0;
    for (let i = 0; i < rgba.length; i += 4) {
      const d = Math.abs(rgba[i] - bg[0]) + Math.abs(rgba[i + 1] - bg[1]) + Math.abs(rgba[i + 2] - bg[2]);
      if (d > 40) ++differing;
      else if (d <= 6) ++clear;
    }
    const total = rgba.length / 4;
    return { width: c.width, height: c.height, differing_fraction: differing / total, clear_fraction: clear / total };
  }, png, background);
  result.canvas = pixels;
  result.scene_entities = await page.evaluate(() => window.hxView.sceneEntities);
  log(`3-D canvas ${pixels.width}x${pixels.height}: ${(100 * pixels.differing_fraction).toFixed(2)} % of pixels differ from the clear colour ` +
      `(${(100 * pixels.clear_fraction).toFixed(1)} % clear colour); ${result.scene_entities} scene entities`);
  if (pixels.clear_fraction < 0.05) fail("the 3-D canvas does not show its clear colour: WebGL did not draw");
  if (pixels.differing_fraction < 0.002) fail("the 3-D canvas shows nothing but its clear colour");

  if (args.screenshot) {
    await page.screenshot({ path: args.screenshot });
    log(`screenshot ${args.screenshot}`);
  }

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

result.failures = failures;
if (args.result) writeFileSync(args.result, JSON.stringify(result, null, 2));
if (failures.length > 0) {
  console.log(`live_view: ${failures.length} failures`);
  process.exit(1);
}
log("all checks passed");
