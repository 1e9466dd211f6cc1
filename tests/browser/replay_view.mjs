// The live view driving a replay, in a real browser: Debian's chromium,
// headless (tests/browser/browser.mjs), against hx bridge (--allow-publish
// hx/replay/control) beside `hx replay FILE --loop`. tests/browser/
// replay_view_test.cc records the file and starts both, then runs:
//
//   node replay_view.mjs --url http://127.0.0.1:PORT/ --hx build/bin/hx
//        [--screenshot FILE] [--result FILE] [--chromium /usr/bin/chromium] [--timeout-s 120]
//
// HX_DOMAIN is the replay's domain (`hx replay-control state --json` reads the
// replay's own hx/replay/state beside the page). It fails (exit 1, one line
// per failure) unless:
//  1. the page shows the replay's timeline, with its controls enabled, and
//     the replayed hx/cable/a/state arrives;
//  2. the page's pause button pauses the replay: hx/replay/state says paused,
//     and over 2 s its `sent` count does not move, nor does any replayed topic
//     the page counts (hx/replay/state itself keeps coming);
//  3. the page's step button sends exactly one message (`sent` + 1);
//  4. the page's seek (the timeline's slider) back to half way between the
//     plot's oldest sample and the position lands there: the replay's own
//     state (hx replay-control state) and the time the page shows agree
//     within one message (1 ms: the fastest topic's period), and the plot
//     holds nothing newer than the new position, and still what is older;
//  5. a step of a period (0.1 s) moves the replay by that much (within 10 ms:
//     from the next message to the last one within the period), shown alike;
//     then, paused where the demo's scene asks for a force (periods stepped
//     until the page draws its arrow), at the default view (the workspace)
//     every string of platform a shows its tension colour where it projects
//     and the arrow is drawn pink where it projects (tests/browser/browser.mjs,
//     measureDevices, from a screenshot's pixels);
//  6. the rate chosen on the page is the replay's rate;
//  7. no console error, page error, failed request or HTTP error, all along.
import { execFileSync } from "node:child_process";
import { writeFileSync } from "node:fs";
import { parseArgs } from "node:util";

import { describeArrow, describeStrings, judgeDevices, measureDevices, openBrowser, waitInPage } from "./browser.mjs";

const { values: args } = parseArgs({
  options: {
    url: { type: "string" },
    hx: { type: "string" },
    screenshot: { type: "string" },
    result: { type: "string" },
    chromium: { type: "string", default: "/usr/bin/chromium" },
    "timeout-s": { type: "string", default: "120" },
  },
});
if (!args.url || !args.hx) {
  console.error("usage: HX_DOMAIN=N node replay_view.mjs --url http://127.0.0.1:PORT/ --hx build/bin/hx [...]");
  process.exit(2);
}
const ONE_MESSAGE_S = 0.0011; // the fastest replayed topic: hx/cable/a/state at 1 kHz (and float printing)
const PERIOD_S = 0.1;
const PERIOD_GAP_S = 0.01; // how far a period's step may be from PERIOD_S (the gaps between messages)
const failures = [];
const result = { url: args.url };
const pageProblems = [];
const log = (text) => console.log(`replay_view: ${text}`);
const fail = (text) => {
  failures.push(text);
  console.log(`FAIL ${text}`);
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const deadlineMs = Date.now() + Number(args["timeout-s"]) * 1000;
const left = () => Math.max(1000, deadlineMs - Date.now());

/// The replay's own state, read beside the page (hx replay-control state --json).
function replayState() {
  const out = execFileSync(args.hx, ["replay-control", "state", "--json"], { encoding: "utf8", timeout: 20000 });
  return JSON.parse(out.trim().split("\n").pop());
}

async function waitFor(page, what, fn, limitMs = left(), argument = undefined) {
  const value = await waitInPage(page, fn, Math.min(limitMs, left()), argument);
  if (!value) fail(`timed out waiting for ${what}`);
  return value;
}

const pageReplay = (page) => page.evaluate(() => window.hxView.replay);
/// Messages the page counted per replayed topic (its own bridge's status and the replay's state left out).
const replayedCounts = (page) =>
  page.evaluate(() =>
    Object.fromEntries(Object.entries(window.hxView.messages).filter(([t]) => t !== "hx/replay/state" && t !== "hx/diagnostics/status")));

/// The page's shown time against the replay's own state: within one message.
async function checkShownTime(page, what) {
  const own = replayState();
  const shown = await pageReplay(page);
  const difference = Math.abs(shown.shownPositionS - own.position_s);
  log(`${what}: the page shows ${shown.shownPositionS.toFixed(6)} s, the replay says ${own.position_s.toFixed(6)} s (sent ${own.sent})`);
  if (!(difference <= ONE_MESSAGE_S))
    fail(`${what}: the page shows ${shown.shownPositionS} s, the replay is at ${own.position_s} s (${difference.toFixed(6)} s apart, > one message)`);
  return own;
}

const { browser, page } = await openBrowser(args.chromium, pageProblems);
try {
  const response = await page.goto(args.url, { waitUntil: "load", timeout: 30000 });
  if (!response || !response.ok()) fail(`GET ${args.url}: ${response ? response.status() : "no response"}`);

  // 1. The timeline, usable, and the replayed platform's state.
  const start = await waitFor(page, "the replay's timeline with its controls and hx/cable/a/state", () => {
    const v = window.hxView;
    const r = v.replay;
    const button = document.querySelector("[data-replay=toggle]");
    return r.visible && r.canPublish && r.states > 0 && !button.disabled && (v.messages["hx/cable/a/state"] ?? 0) > 0 ? r : null;
  });
  if (!start) throw new Error("no replay on the page");
  result.duration_s = start.durationS;
  log(`timeline: ${start.positionS.toFixed(3)} / ${start.durationS.toFixed(3)} s, ${start.paused ? "paused" : "playing"}, rate ${start.rate}`);

  // 2. Pause, from the page's button.
  if (!start.paused) await page.click("[data-replay=toggle]");
  const paused = await waitFor(page, "hx/replay/state to say paused", () => (window.hxView.replay.paused ? window.hxView.replay : null), 15000);
  if (paused) {
    await sleep(500); // what was on its way when the replay paused
    const before = { replay: await pageReplay(page), counts: await replayedCounts(page), own: replayState() };
    await sleep(2000);
    const after = { replay: await pageReplay(page), counts: await replayedCounts(page), own: replayState() };
    result.paused = { sent_before: before.own.sent, sent_after: after.own.sent, states_during: after.replay.states - before.replay.states };
    log(`paused: sent ${before.own.sent} -> ${after.own.sent} over 2 s; the page counted ${JSON.stringify(before.counts)} -> ${JSON.stringify(after.counts)}; ${result.paused.states_during} states meanwhile`);
    if (after.own.sent !== before.own.sent) fail(`paused, the replay still sent ${after.own.sent - before.own.sent} messages in 2 s`);
    if (after.replay.sent !== before.replay.sent) fail(`paused, the page's hx/replay/state counted ${before.replay.sent} -> ${after.replay.sent}`);
    for (const [topic, n] of Object.entries(after.counts))
      if (n !== (before.counts[topic] ?? 0)) fail(`paused, the page still received ${n - (before.counts[topic] ?? 0)} messages of ${topic}`);
    if (!(after.replay.states > before.replay.states)) fail("paused, hx/replay/state stopped coming to the page");
    await checkShownTime(page, "paused");

    // 3. One step: exactly one message.
    await page.click("[data-replay=step]");
    const stepped = await waitFor(page, "the step's state", (sent) => (window.hxView.replay.sent > sent ? window.hxView.replay : null), 15000, before.own.sent);
    await sleep(500);
    const own = await checkShownTime(page, "after one step");
    result.step = { sent_before: before.own.sent, sent_after: own.sent };
    if (stepped && own.sent !== before.own.sent + 1) fail(`one step sent ${own.sent - before.own.sent} messages (not 1)`);

    // 4. Seek back, from the timeline's slider: half way between the plot's
    // oldest sample and the position, so that the plot keeps what is older
    // and must drop what is newer.
    const oldest = await page.evaluate(() => window.hxView.chartOldest()["platform/a"] - window.hxView.replay.startS);
    const target = Math.round(Math.max(0.2, (Math.max(0, oldest) + own.position_s) / 2) * 1000) / 1000;
    if (!(own.position_s > target + 0.1)) fail(`the replay is at ${own.position_s} s: too early to seek back to ${target} s`);
    await page.evaluate((t) => {
      const slider = document.querySelector("[data-replay=seek]");
      slider.value = String(t);
      slider.dispatchEvent(new Event("input"));
      slider.dispatchEvent(new Event("change"));
    }, target);
    const sought = await waitFor(page, `the seek to ${target} s`, (t) => {
      const r = window.hxView.replay;
      return Math.abs(r.positionS - t) < 0.05 && r.shownPositionS !== null && Math.abs(r.shownPositionS - t) < 0.05 ? r : null;
    }, 15000, target);
    if (sought) {
      await sleep(500);
      const at = await checkShownTime(page, `after the seek to ${target} s`);
      result.seek = { target_s: target, position_s: at.position_s, page_seeks: await page.evaluate(() => window.hxView.replaySeeks) };
      if (!(Math.abs(at.position_s - target) <= 0.01)) fail(`the seek to ${target} s landed at ${at.position_s} s`);
      // Nothing newer than the new position on the plot (stamps are acquisition
      // times, a little before the recorder's log times).
      const newest = await page.evaluate(() => window.hxView.chartNewest()["platform/a"]);
      const newestLogS = newest === null ? null : newest - sought.startS;
      result.seek.plot_newest_s = newestLogS;
      log(`after the seek the plot's newest sample is at ${newestLogS === null ? "none" : newestLogS.toFixed(6)} s of log time`);
      if (newestLogS === null) fail(`seeking back to ${at.position_s} s emptied the plot (its samples from ${oldest} s were older)`);
      else if (newestLogS > at.position_s + ONE_MESSAGE_S)
        fail(`after seeking to ${at.position_s} s the plot still shows a sample at ${newestLogS} s`);
      if (!(result.seek.page_seeks >= 1)) fail("the page did not see its seek back");

      // 5. A period.
      await page.$eval("[data-replay=period]", (input, p) => (input.value = String(p)), PERIOD_S);
      await page.click("[data-replay=step-period]");
      await waitFor(page, "the period's state", (p) => (window.hxView.replay.positionS >= p ? true : null), 15000, at.position_s + PERIOD_S / 2);
      await sleep(500);
      const later = await checkShownTime(page, `after a step of ${PERIOD_S} s`);
      result.period = { from_s: at.position_s, to_s: later.position_s, sent: later.sent - at.sent };
      const moved = later.position_s - at.position_s;
      // The period counts from the next message (a seek lands between two),
      // to the last message within it: off by less than the recording's gaps
      // between messages (a few ms: a loaded recorder).
      if (!(Math.abs(moved - PERIOD_S) < PERIOD_GAP_S))
        fail(`a step of ${PERIOD_S} s moved the replay by ${moved.toFixed(6)} s`);
      if (!(later.sent > at.sent)) fail(`a step of ${PERIOD_S} s sent no message`);
      const newestAfter = await waitFor(page, "the period's samples on the plot", () => window.hxView.chartNewest()["platform/a"], 5000);
      if (newestAfter && newestAfter - sought.startS > later.position_s + ONE_MESSAGE_S)
        fail(`after the period the plot shows a sample at ${newestAfter - sought.startS} s, past the replay's ${later.position_s} s`);

      // The devices at the default view, paused where the scene asks for a
      // force (the demo's walls push back about 60 % of the time): periods
      // stepped until the page draws an arrow; then the strings' colours and
      // the arrow where they project, from the screenshot's pixels.
      let force = null;
      for (let k = 0; k < 40 && !force; ++k) {
        force = await page.evaluate(() => {
          const v = window.hxView;
          return v.wrenchOf.a >= 0.05 && v.project()?.arrows.some((a) => a.id === "platform_a/wrench") ? v.wrenchOf.a : null;
        });
        if (force) break;
        const renders = await page.evaluate(() => window.hxView.sceneRenders);
        await page.click("[data-replay=step-period]");
        await sleep(300);
        await waitInPage(page, (n) => window.hxView.sceneRenders > n, 15000, renders);
      }
      if (!force) fail("no force asked for by the demo's scene within 40 periods of the replay");
      else {
        log(`paused at ${(await pageReplay(page)).positionS.toFixed(3)} s, the scene asks platform a for ${force.toFixed(2)} N`);
        const measured = await measureDevices(page, await page.$("#scene"), "a");
        result.devices = measured;
        log(`strings at the default view: ${describeStrings(measured)}`);
        if (measured.arrow) log(`the force's arrow: ${describeArrow(measured)}`);
        for (const problem of judgeDevices(measured, { arrow: true })) fail(problem);
        const preset = await page.evaluate(() => window.hxView.preset);
        if (preset !== "workspace") fail(`the default view is '${preset}', not the workspace`);
        if (args.screenshot) {
          await page.screenshot({ path: args.screenshot });
          log(`screenshot ${args.screenshot} (paused, the force's arrow drawn)`);
        }
      }
    }
  }

  // 6. The rate, from the page's select; then playing again.
  await page.select("[data-replay=rate]", "2");
  await waitFor(page, "the replay's rate to be 2", () => (window.hxView.replay.rate === 2 ? true : null), 15000);
  await page.click("[data-replay=toggle]");
  await waitFor(page, "the replay to play again", () => (window.hxView.replay.paused === false ? true : null), 15000);
  const own = replayState();
  if (own.rate !== 2) fail(`the replay's own rate is ${own.rate}, the page chose 2`);
  result.rate = own.rate;
  await sleep(1000);

  // 7. No problem on the page, all along.
  const errors = await page.evaluate(() => ({ errors: window.hxView.errors, messages: window.hxView.errorMessages }));
  for (const problem of pageProblems) fail(problem);
  if (errors.errors > 0) fail(`the page reported ${errors.errors} errors: ${errors.messages.join("; ")}`);
} catch (e) {
  fail(`${e.stack ?? e}`);
} finally {
  await browser.close();
}

result.failures = failures;
if (args.result) writeFileSync(args.result, JSON.stringify(result, null, 2));
if (failures.length > 0) {
  console.log(`replay_view: ${failures.length} failures`);
  process.exit(1);
}
log("all checks passed");
