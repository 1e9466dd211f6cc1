// The replay's timeline (docs/live_view.md, "Driving a replay"): shown while
// `hx replay` runs (hx/replay/state advertised), it says where the replay is
// (the file's span, the log time of the last message sent, rate, paused,
// messages sent) and drives it: pause/resume, step one message, step a
// period, seek, rate, each an hx/replay/control sample published through the
// bridge (its clientPublish capability: `hx bridge --allow-publish
// hx/replay/control`, with the `operator` role under DDS Security). The
// sample is CDR written from the IDL that hx/replay/state's channel carries
// (replay.idl defines both types).

import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageWriter } from "@foxglove/omgidl-serialization";

export const REPLAY_STATE = "hx/replay/state";
export const REPLAY_CONTROL = "hx/replay/control";
const CONTROL_CHANNEL_ID = 1; // the page's only client channel
// hx::ReplayCommand (idl/hx/replay.idl)
export const COMMANDS = { pause: 0, resume: 1, toggle: 2, step: 3, "step-period": 4, seek: 5, rate: 6, quit: 7 };

export class ReplayBar {
  /// root: the bar's element; client: the FoxgloveClient; onSeek(newPositionS,
  /// startNs): the page drops what is newer than the new position.
  constructor(root, client, { onSeek, reportError }) {
    this.root = root;
    this.client = client;
    this.onSeek = onSeek;
    this.reportError = reportError;
    this.state = null; // the newest hx/replay/state, as shown
    this.channelId = null; // hx/replay/state's channel
    this.states = 0;
    this.sentControls = 0;
    this.writer = null;
    this.canPublish = false;
    this.advertised = false;
    this.seq = 0n;
    this.dragging = false;
    this.element = (name) => root.querySelector(`[data-replay=${name}]`);
    this.element("toggle").addEventListener("click", () => this.send(this.state?.paused ? "resume" : "pause"));
    this.element("step").addEventListener("click", () => this.send("step", 1));
    this.element("step-period").addEventListener("click", () => this.send("step-period", Number(this.element("period").value) || 0));
    this.element("rate").addEventListener("change", (e) => this.send("rate", Number(e.target.value)));
    const slider = this.element("seek");
    slider.addEventListener("input", () => {
      this.dragging = true;
      this.element("time").textContent = `${Number(slider.value).toFixed(3)} s`;
    });
    slider.addEventListener("change", () => {
      this.dragging = false;
      this.seek(Number(slider.value));
    });
  }

  /// The server's capabilities (serverInfo) and whether the replay's channel is here.
  setServer(capabilities) {
    this.canPublish = (capabilities ?? []).includes("clientPublish");
    this.advertised = false;
    this.updateEnabled();
  }

  /// hx/replay/state advertised (its schema also defines hx::ReplayControl) or gone (null).
  setStateChannel(channel) {
    this.root.hidden = channel === null;
    this.channelId = channel?.id ?? null;
    if (channel === null) {
      this.state = null;
      return;
    }
    try {
      this.writer = new MessageWriter("hx::ReplayControl", parseIDL(channel.schema));
    } catch (e) {
      this.writer = null;
      this.reportError(`${REPLAY_CONTROL}: cannot write hx::ReplayControl from ${channel.topic}'s schema: ${e.message}`);
    }
    this.updateEnabled();
  }

  updateEnabled() {
    const usable = this.canPublish && this.writer !== null;
    for (const control of this.root.querySelectorAll("button, input, select")) control.disabled = !usable;
    this.element("hint").textContent = usable
      ? ""
      : "read-only bridge: start it with --allow-publish hx/replay/control to drive the replay from here";
  }

  seek(positionS) {
    this.send("seek", positionS);
  }

  /// One hx/replay/control sample; false when it could not be sent.
  send(command, value = 0) {
    if (!this.canPublish || !this.writer) return false;
    if (!this.advertised) {
      this.client.advertise({ id: CONTROL_CHANNEL_ID, topic: REPLAY_CONTROL, encoding: "cdr", schemaName: "hx::ReplayControl" });
      this.advertised = true;
    }
    // stamp_ns: CLOCK_REALTIME ns; the replay ignores controls stamped before it started.
    const stampNs = BigInt(Date.now()) * 1000000n;
    const payload = this.writer.writeMessage({
      header: { seq: ++this.seq, stamp_ns: stampNs, source: "live_view" },
      command: COMMANDS[command],
      value,
    });
    if (!this.client.publish(CONTROL_CHANNEL_ID, payload)) return false;
    ++this.sentControls;
    return true;
  }

  /// A new hx/replay/state: shown, and a jump back (a seek, a new pass) told to the page.
  update(m) {
    ++this.states;
    const previous = this.state;
    const state = {
      positionS: m.position_s,
      durationS: m.duration_s,
      rate: m.rate,
      paused: m.paused,
      sent: Number(m.sent),
      pass: m.pass,
      controlStampNs: BigInt(m.control_stamp_ns),
      startNs: BigInt(m.start_ns ?? 0n),
    };
    this.state = state;
    if (previous && (state.positionS < previous.positionS - 1e-9 || state.pass !== previous.pass)) this.onSeek(state.positionS, state.startNs);
    this.render();
  }

  render() {
    const s = this.state;
    if (!s) return;
    const time = this.element("time");
    if (!this.dragging) {
      time.textContent = `${s.positionS.toFixed(3)} s`;
      time.dataset.positionS = String(s.positionS);
      const slider = this.element("seek");
      slider.max = String(s.durationS);
      slider.value = String(s.positionS);
    }
    this.element("span").textContent = `/ ${s.durationS.toFixed(3)} s`;
    this.element("toggle").textContent = s.paused ? "▶ resume" : "❚❚ pause";
    this.element("info").textContent = `${s.paused ? "paused" : "playing"} · rate ${s.rate} · ${s.sent} messages sent${s.pass > 1 ? ` · pass ${s.pass}` : ""}`;
    const rate = this.element("rate");
    if (document.activeElement !== rate) {
      const option = [...rate.options].find((o) => Math.abs(Number(o.value) - s.rate) < 1e-9);
      if (option) rate.value = option.value;
    }
  }
}
