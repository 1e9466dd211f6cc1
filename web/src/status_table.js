// The `hx status` table from hx/diagnostics/status (hx::ComponentStatus,
// idl/hx/diagnostics.idl): one row per component name, its newest sample,
// the columns of `hx status` (deploy/cli/status.cc) plus the age of the row.

const STATE_NAMES = ["starting", "running", "degraded", "stopping", "failed"];
const STALE_AFTER_S = 3.5; // statuses come at 1 Hz

export class StatusTable {
  constructor(tbody) {
    this.tbody = tbody;
    this.latest = new Map(); // name -> { status, receivedMs }
    this.dirty = false;
  }

  update(status) {
    this.latest.set(status.name, { status, receivedMs: performance.now() });
    this.dirty = true;
  }

  clear() {
    this.latest.clear();
    this.dirty = true;
  }

  /// The rows as shown: [{name, state, rateHz, ...}], sorted by name.
  rows() {
    const now = performance.now();
    return [...this.latest.values()]
      .map(({ status: c, receivedMs }) => ({
        name: c.name,
        host: c.host,
        pid: c.pid,
        state: STATE_NAMES[c.state] ?? `state ${c.state}`,
        rateHz: c.loop_rate_hz,
        targetHz: c.target_rate_hz,
        jitterP99Us: c.target_rate_hz > 0 ? c.jitter_p99_us : null,
        deadlineMisses: Number(c.deadline_misses),
        extra: [c.last_error, ...(c.values ?? []).map((v) => `${v.name}=${formatValue(v.value)}`)]
          .filter((s) => s)
          .join(" "),
        ageS: (now - receivedMs) / 1000,
      }))
      .sort((a, b) => (a.name < b.name ? -1 : a.name > b.name ? 1 : 0));
  }

  /// Re-renders (called about twice a second: ages move on their own).
  render() {
    const rows = this.rows();
    const fragment = document.createDocumentFragment();
    for (const r of rows) {
      const tr = document.createElement("tr");
      tr.dataset.component = r.name;
      if (r.ageS > STALE_AFTER_S) tr.classList.add("stale");
      const cells = [
        r.name,
        r.host,
        String(r.pid),
        r.state,
        r.rateHz.toFixed(1),
        r.jitterP99Us === null ? "-" : `${r.jitterP99Us.toFixed(0)} us`,
        String(r.deadlineMisses),
        `${r.ageS.toFixed(1)} s`,
        r.extra,
      ];
      cells.forEach((text, i) => {
        const td = document.createElement("td");
        td.textContent = text;
        if (i === 3) td.className = `state state-${r.state}`;
        if (i === 8) td.className = "extra";
        tr.appendChild(td);
      });
      fragment.appendChild(tr);
    }
    this.tbody.replaceChildren(fragment);
    this.dirty = false;
    return rows.length;
  }
}

function formatValue(v) {
  if (!Number.isFinite(v)) return String(v);
  if (Number.isInteger(v)) return String(v);
  return Number(v.toPrecision(4)).toString();
}
