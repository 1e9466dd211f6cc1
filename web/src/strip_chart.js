// A strip chart on a 2-D canvas: N series over the last `windowS` seconds,
// newest at the right edge, with a legend and a y axis that is either fixed
// or grows to fit. No library. Samples go in with push(t_s, values); draw()
// repaints only when something new arrived (or the canvas was resized) and
// says whether it painted.

export class StripChart {
  constructor(canvas, { title, unit, labels, colors, windowS = 10, yMin = 0, yMax = 1, fixedY = false, capacity = 4096 }) {
    this.canvas = canvas;
    this.context = canvas.getContext("2d");
    this.title = title;
    this.unit = unit;
    this.labels = labels;
    this.colors = colors;
    this.windowS = windowS;
    this.yMinDefault = yMin;
    this.yMaxDefault = yMax;
    this.fixedY = fixedY;
    this.capacity = capacity;
    this.times = new Float64Array(capacity);
    this.values = labels.map(() => new Float64Array(capacity));
    this.count = 0; // samples held (ring)
    this.head = 0; // next slot
    this.dirty = true;
    this.latest = null;
    this.timeOrigin = null; // s: the time axis then says t - timeOrigin (a replay's log time)
  }

  setTimeOrigin(origin) {
    if (origin === this.timeOrigin) return;
    this.timeOrigin = origin;
    this.dirty = true;
  }

  /// t_s: the sample's time in seconds (any origin); a time earlier than the
  /// newest (a replay seeked or restarted) starts the chart afresh.
  push(t_s, values) {
    if (this.count > 0 && t_s < this.newestTime() - 1e-6) this.clear();
    this.times[this.head] = t_s;
    for (let i = 0; i < this.values.length; ++i) this.values[i][this.head] = values[i];
    this.head = (this.head + 1) % this.capacity;
    this.count = Math.min(this.count + 1, this.capacity);
    this.latest = Array.from(values);
    this.dirty = true;
  }

  /// Drops the samples newer than t_s (a replay sought back: what is shown
  /// stops at the new position until samples from there arrive).
  clearAfter(t_s) {
    let dropped = 0;
    while (this.count > 0 && this.newestTime() > t_s) {
      this.head = (this.head - 1 + this.capacity) % this.capacity;
      --this.count;
      ++dropped;
    }
    if (dropped > 0) this.dirty = true;
    return dropped;
  }

  clear() {
    this.count = 0;
    this.head = 0;
    this.dirty = true;
  }

  oldestTime() {
    return this.times[(this.head - this.count + this.capacity) % this.capacity];
  }

  newestTime() {
    return this.times[(this.head - 1 + this.capacity) % this.capacity];
  }

  resizeToDisplay() {
    const ratio = window.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const height = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
      this.dirty = true;
    }
    return ratio;
  }

  draw() {
    const ratio = this.resizeToDisplay();
    if (!this.dirty) return false;
    this.dirty = false;
    const g = this.context;
    const w = this.canvas.width;
    const h = this.canvas.height;
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.fillStyle = "#15181d";
    g.fillRect(0, 0, w, h);
    g.scale(ratio, ratio);
    const cw = w / ratio;
    const ch = h / ratio;
    const left = 44;
    const right = 8;
    const bottom = 18;
    const legend = this.layoutLegend(g, left, cw - right);
    const top = legend.height + 6;
    const plotW = Math.max(1, cw - left - right);
    const plotH = Math.max(1, ch - top - bottom);

    // The samples inside the window, oldest first.
    const newest = this.count > 0 ? this.newestTime() : 0;
    const start = newest - this.windowS;
    let yMin = this.yMinDefault;
    let yMax = this.yMaxDefault;
    const first = (this.head - this.count + this.capacity) % this.capacity;
    if (!this.fixedY) {
      for (let k = 0; k < this.count; ++k) {
        const slot = (first + k) % this.capacity;
        if (this.times[slot] < start) continue;
        for (const series of this.values) {
          const v = series[slot];
          if (Number.isFinite(v)) {
            if (v < yMin) yMin = v;
            if (v > yMax) yMax = v;
          }
        }
      }
      const step = niceStep((yMax - yMin) / 4);
      yMin = Math.floor(yMin / step) * step;
      yMax = Math.ceil(yMax / step) * step;
    }
    if (yMax <= yMin) yMax = yMin + 1;
    const x = (t) => left + ((t - start) / this.windowS) * plotW;
    const y = (v) => top + (1 - (v - yMin) / (yMax - yMin)) * plotH;

    // Grid and axis labels.
    g.font = "11px system-ui, sans-serif";
    g.lineWidth = 1;
    g.strokeStyle = "#2c323b";
    g.fillStyle = "#8a94a3";
    g.textAlign = "right";
    g.textBaseline = "middle";
    const step = niceStep((yMax - yMin) / 4);
    for (let v = yMin; v <= yMax + step * 1e-6; v += step) {
      g.beginPath();
      g.moveTo(left, y(v));
      g.lineTo(left + plotW, y(v));
      g.stroke();
      g.fillText(formatTick(v, step), left - 4, y(v));
    }
    g.textAlign = "center";
    g.textBaseline = "top";
    for (let s = 0; s <= this.windowS; s += 2) {
      const t = newest - s;
      g.beginPath();
      g.moveTo(x(t), top);
      g.lineTo(x(t), top + plotH);
      g.stroke();
      g.textAlign = s === 0 ? "right" : "center";
      // A replay's log time when the page knows its origin, else the age.
      const label = this.timeOrigin !== null ? `${(t - this.timeOrigin).toFixed(1)} s` : s === 0 ? "now" : `-${s} s`;
      if (this.timeOrigin === null || t >= this.timeOrigin) g.fillText(label, x(t), top + plotH + 3); // no log time before the file's start
    }

    // The series.
    g.save();
    g.beginPath();
    g.rect(left, top, plotW, plotH);
    g.clip();
    g.lineWidth = 1.5;
    for (let i = 0; i < this.values.length; ++i) {
      const series = this.values[i];
      g.strokeStyle = this.colors[i % this.colors.length];
      g.beginPath();
      let pen = false;
      for (let k = 0; k < this.count; ++k) {
        const slot = (first + k) % this.capacity;
        const t = this.times[slot];
        const v = series[slot];
        if (t < start - 0.5 || !Number.isFinite(v)) {
          pen = false;
          continue;
        }
        if (pen) g.lineTo(x(t), y(v));
        else g.moveTo(x(t), y(v));
        pen = true;
      }
      g.stroke();
      // A few samples (a paused replay stepped): each a dot, a lone one visible too.
      if (this.count < 20) {
        g.fillStyle = g.strokeStyle;
        for (let k = 0; k < this.count; ++k) {
          const slot = (first + k) % this.capacity;
          if (this.times[slot] >= start && Number.isFinite(series[slot])) g.fillRect(x(this.times[slot]) - 2, y(series[slot]) - 2, 4, 4);
        }
      }
    }
    g.restore();

    // Title and legend with the newest values.
    g.textAlign = "left";
    g.textBaseline = "top";
    for (const item of legend.items) {
      g.font = item.font;
      if (item.series === undefined) {
        g.fillStyle = "#d7dde6";
      } else {
        g.fillStyle = this.colors[item.series % this.colors.length];
        g.fillRect(item.x, item.y + 4, 8, 3);
        g.fillStyle = "#b8c0cc";
      }
      g.fillText(item.text, item.x + (item.series === undefined ? 0 : 11), item.y);
    }
    if (this.count === 0) {
      g.fillStyle = "#6b7480";
      g.textAlign = "center";
      g.textBaseline = "middle";
      g.fillText("waiting for samples", left + plotW / 2, top + plotH / 2);
    }
    return true;
  }
}

StripChart.prototype.layoutLegend = function (g, left, rightEdge) {
  // The title, then one entry per series with its newest value, wrapped.
  const lineHeight = 15;
  const items = [];
  let x = left;
  let y = 4;
  const place = (text, font, series) => {
    g.font = font;
    const width = g.measureText(text).width + (series === undefined ? 12 : 22);
    if (x + width > rightEdge && x > left) {
      x = left;
      y += lineHeight;
    }
    items.push({ text, font, series, x, y });
    x += width;
  };
  place(`${this.title} (${this.unit})`, "12px system-ui, sans-serif", undefined);
  for (let i = 0; i < this.labels.length; ++i) {
    const value = this.latest ? this.latest[i] : NaN;
    place(`${this.labels[i]} ${Number.isFinite(value) ? value.toFixed(this.unit === "N" ? 1 : 2) : "-"}`, "11px system-ui, sans-serif", i);
  }
  return { items, height: y + lineHeight };
};

function niceStep(raw) {
  if (!(raw > 0)) return 1;
  const power = 10 ** Math.floor(Math.log10(raw));
  const fraction = raw / power;
  return (fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10) * power;
}

function formatTick(v, step) {
  const decimals = Math.max(0, -Math.floor(Math.log10(step)));
  return (Math.abs(v) < step * 1e-6 ? 0 : v).toFixed(decimals);
}
