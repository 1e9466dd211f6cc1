// What the browser tests share: Debian's chromium, headless, driven by
// puppeteer-core (it downloads no browser), with software WebGL; every
// console error, page error, failed request and HTTP error collected; and
// the page's pixels read back from a screenshot.
import { writeFileSync } from "node:fs";

import puppeteer from "puppeteer-core";

/// Launches chromium (1280x720) and opens a page that records its problems in `problems`.
export async function openBrowser(chromium, problems) {
  const browser = await puppeteer.launch({
    executablePath: chromium,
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
  const page = await browser.newPage();
  page.on("console", (message) => {
    if (message.type() === "error") problems.push(`console error: ${message.text()}`);
  });
  page.on("pageerror", (error) => problems.push(`page error: ${error.message}`));
  page.on("requestfailed", (request) => problems.push(`request failed: ${request.url()} (${request.failure()?.errorText})`));
  page.on("response", (response) => {
    if (response.status() >= 400) problems.push(`HTTP ${response.status()}: ${response.url()}`);
  });
  return { browser, page };
}

/// Polls fn(argument) (evaluated in the page) until it returns a truthy value
/// or `limitMs` passes; then undefined.
export async function waitInPage(page, fn, limitMs, argument = undefined) {
  const end = Date.now() + limitMs;
  for (;;) {
    const value = await page.evaluate(fn, argument).catch(() => undefined);
    if (value) return value;
    if (Date.now() > end) return undefined;
    await new Promise((r) => setTimeout(r, 250));
  }
}

/// Two animation frames: what the page last drew is on screen.
export async function nextFrames(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

/// The pixels of a screenshot of `element` (PNG decoded by the page itself):
/// { width, height, rgba (a Buffer, 4 bytes a pixel) }, in CSS pixels of the element
/// (the viewport's device scale is 1). With `savePath`, that PNG is also written there.
export async function elementPixels(page, element, savePath = undefined) {
  return decodePng(page, await element.screenshot({ encoding: "base64" }), savePath);
}

/// A PNG (base64) decoded by the page: { width, height, rgba }; also written to `savePath` when given.
async function decodePng(page, png, savePath = undefined) {
  if (savePath) writeFileSync(savePath, Buffer.from(png, "base64"));
  return page.evaluate(async (data) => {
    const image = new Image();
    image.src = `data:image/png;base64,${data}`;
    await image.decode();
    const c = document.createElement("canvas");
    c.width = image.width;
    c.height = image.height;
    const g = c.getContext("2d");
    g.drawImage(image, 0, 0);
    const bytes = g.getImageData(0, 0, c.width, c.height).data;
    let binary = "";
    for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return { width: c.width, height: c.height, rgba: btoa(binary) };
  }, png).then((p) => ({ ...p, rgba: Buffer.from(p.rgba, "base64") }));
}

/// What the 3-D view draws, held still: window.hxView.project() (where the
/// strings, arrows and cubes are drawn, canvas pixels) and the pixels of a
/// screenshot of `canvas` showing that very render (also written to
/// `savePath` when given). With `canvasOnly`, what the page lays over the
/// canvas (the HTML labels, each in its object's colour; the camera
/// controls, whose checkbox is blue; the hint) is hidden for the screenshot.
export async function frozenView(page, canvas, { canvasOnly = false, savePath = undefined } = {}) {
  await page.evaluate(() => (window.hxView.frozen = true));
  await new Promise((r) => setTimeout(r, 200));
  await nextFrames(page);
  const overlays = (hidden) => {
    for (const e of document.getElementById("scene").parentElement.children)
      if (e.id !== "scene") e.style.visibility = hidden ? "hidden" : "";
  };
  const size = () => page.evaluate(() => `${document.getElementById("scene").clientWidth}x${document.getElementById("scene").clientHeight}`);
  if (canvasOnly) await page.evaluate(overlays, true);
  // Software WebGL runs in the GPU process behind the page: renders queued
  // there may reach the screen after the page's last render(). A screenshot
  // counts once the next one, taken after the GPU finished and two more
  // frames, equals it. The canvas may be resized meanwhile (the status table
  // below it grows a row): the render is then shown stretched to the new
  // size, as project() (the same camera, the canvas's size now) places it;
  // the projection is read at the size of the screenshot.
  let png = null;
  let projected = null;
  for (let attempt = 0; attempt < 8; ++attempt) {
    const before = await size();
    await page.evaluate(() => {
      const gl = document.getElementById("scene").getContext("webgl2");
      gl?.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4)); // waits for the queued commands
    });
    await nextFrames(page);
    const next = await canvas.screenshot({ encoding: "base64" });
    projected = await page.evaluate(() => window.hxView.project());
    const same = png === next && before === (await size());
    png = next;
    if (same) break;
  }
  if (canvasOnly) await page.evaluate(overlays, false);
  await page.evaluate(() => (window.hxView.frozen = false));
  return { projected, pixels: await decodePng(page, png, savePath) };
}

/// The pixel at (x, y) as [r, g, b], or null outside.
export function pixelAt(pixels, x, y) {
  const xi = Math.round(x);
  const yi = Math.round(y);
  if (xi < 0 || yi < 0 || xi >= pixels.width || yi >= pixels.height) return null;
  const i = 4 * (yi * pixels.width + xi);
  return [pixels.rgba[i], pixels.rgba[i + 1], pixels.rgba[i + 2]];
}

/// Whether a pixel within `radius` of (x, y) passes `accept([r, g, b])`.
export function nearPixel(pixels, x, y, radius, accept) {
  for (let dy = -radius; dy <= radius; ++dy)
    for (let dx = -radius; dx <= radius; ++dx) {
      const p = pixelAt(pixels, x + dx, y + dy);
      if (p && accept(p)) return true;
    }
  return false;
}

/// Colours within `tolerance` (sum of absolute differences, 0..255 each).
export function closeColour(p, expected, tolerance) {
  return Math.abs(p[0] - expected[0]) + Math.abs(p[1] - expected[1]) + Math.abs(p[2] - expected[2]) <= tolerance;
}

// The force's arrow: pink (1, 0.1, 0.75) lit by the view's lights (Lambert):
// red and blue well above green, whatever the shading.
export const isPink = (p) => p[0] > 120 && p[2] > 0.45 * p[0] && p[1] < 0.55 * p[0] && p[2] - p[1] > 40;

/// Where platform `platform`'s strings and force arrow are drawn now
/// (window.hxView.project(): canvas pixels) against the pixels of a
/// screenshot of the canvas, the view held still in between (no 3-D render).
/// Each string: 15 points from 15 % to 85 % of its length (its ends meet the
/// frame and the effector's other lines), each matched when a pixel within
/// 2 px has the string's colour (within 60); the arrow: its shaft's middle and
/// its head's base, each matched when a pixel within 3 px is pink.
export async function measureDevices(page, canvas, platform) {
  const { projected, pixels } = await frozenView(page, canvas);
  const entity = projected?.strings.find((e) => e.id === `platform_${platform}/strings`);
  const strings = (entity?.lines ?? []).map((line, i) => {
    const [a, b] = line.points;
    const expected = line.colors[0].map((c) => Math.round(255 * c));
    let inside = 0;
    let matched = 0;
    for (let k = 0; k < 15 && a && b; ++k) {
      const t = 0.15 + (0.7 * k) / 14;
      const x = a[0] + t * (b[0] - a[0]);
      const y = a[1] + t * (b[1] - a[1]);
      if (x < 0 || y < 0 || x >= pixels.width || y >= pixels.height) continue;
      ++inside;
      if (nearPixel(pixels, x, y, 2, (p) => closeColour(p, expected, 60))) ++matched;
    }
    const lengthPx = a && b ? Math.hypot(b[0] - a[0], b[1] - a[1]) : 0;
    return { string: i + 1, colour: expected, length_px: Math.round(lengthPx), samples: inside, matched };
  });
  const found = projected?.arrows.find((e) => e.id === `platform_${platform}/wrench`);
  let arrow = null;
  if (found) {
    const points = [found.middle, found.head].filter((p) => p);
    arrow = { ...found, points: points.length, pink_points: points.filter((p) => nearPixel(pixels, p[0], p[1], 3, isPink)).length };
  }
  return { platform, strings, arrow, width: pixels.width, height: pixels.height };
}

export function describeStrings(m) {
  return m.strings.map((s) => `T${s.string} rgb(${s.colour}) ${s.length_px} px ${s.matched}/${s.samples}`).join(", ");
}

export function describeArrow(m) {
  const a = m.arrow;
  return `tail ${a.tail?.map(Math.round)}, tip ${a.tip?.map(Math.round)}, pink at ${a.pink_points} of ${a.points} points`;
}

/// The problems of measureDevices' figures: every string in view; each one
/// that projects MIN_JUDGED_PX long or more (6 of the 8 at least) showing its
/// colour along a third of it at least (the effector, the hand or another
/// string may cover a part), three quarters of their points in all; with
/// `arrow`, the arrow drawn pink at both its points.
const MIN_JUDGED_PX = 12;
export function judgeDevices(m, { arrow = false } = {}) {
  const problems = [];
  const p = `platform ${m.platform}`;
  if (m.strings.length !== 8) problems.push(`${p} has ${m.strings.length} strings drawn, not 8`);
  let judged = 0;
  let matched = 0;
  for (const s of m.strings) {
    if (s.samples < 15) problems.push(`string ${s.string} of ${p} is not wholly inside the view (${s.samples}/15 points)`);
    if (s.length_px < MIN_JUDGED_PX) continue; // seen end-on: its 15 points fall on one spot, where another string may end
    judged += 15;
    matched += s.matched;
    if (s.matched < 5) problems.push(`string ${s.string} of ${p} shows its tension colour rgb(${s.colour}) at ${s.matched} of 15 points (< 5)`);
  }
  if (judged < 6 * 15) problems.push(`only ${judged / 15} strings of ${p} project ${MIN_JUDGED_PX} px long or more (< 6)`);
  if (matched < 0.75 * judged) problems.push(`the strings of ${p} show their tension colours at ${matched} of ${judged} points (< 3/4)`);
  if (arrow) {
    if (!m.arrow) problems.push(`no arrow for the force ${p} is asked for`);
    else if (m.arrow.points < 2 || m.arrow.pink_points < 2)
      problems.push(`the force's arrow of ${p} is not drawn where it projects (pink at ${m.arrow.pink_points} of 2 points)`);
  }
  return problems;
}
