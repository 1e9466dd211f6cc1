#!/usr/bin/env bash
# Soak: the simulated lab with the recorder for N minutes, then a report of
#   - sequence gaps per topic from the recording (hx info): 0 on reliable
#     topics; on best-effort topics the loss is counted and shown;
#   - resident memory of every process, sampled every 10 s: growth after a
#     60 s warm-up (pass: <= 1 MB per process);
#   - deadline misses and command timeouts per component (hx status at the end);
#   - hx info's verdict on the recording (pass: ok, no diagnostics).
# Usage: bench/soak.sh [MINUTES] [BUILD_DIR]      (default 10 minutes)
# Output: the report on stdout; samples, status and logs in a kept scratch dir.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
minutes="${1:-10}"
build="${2:-$here/build}"
bin="$build/bin"
for b in hx hx_recorder hx_cable_gateway hx_tension_solver hx_scene_service hx_lookup_service hx_dexmo_gateway hx_frames; do
  [ -x "$bin/$b" ] || { echo "soak: $bin/$b not built (cmake --build $build)" >&2; exit 2; }
done
seconds=$((minutes * 60))
out="$(mktemp -d /tmp/hx-soak.XXXXXX)"
domain="${HX_DOMAIN:-62}"
echo "# soak: sim_lab with the recorder, ${minutes} min, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ); files in $out"
fastdds shm clean >/dev/null 2>&1 || true
"$bin/hx" launch "$here/config/deploy/sim_lab.yaml" --domain "$domain" --record "$out" --duration "$seconds" \
  >"$out/launch.log" 2>&1 &
launch=$!
start=$(date +%s)
echo "elapsed_s,process,pid,rss_kb" >"$out/rss.csv"
while kill -0 $launch 2>/dev/null; do
  now=$(( $(date +%s) - start ))
  for pid in $(pgrep -P $launch || true); do
    [ -r "/proc/$pid/status" ] || continue
    name=$(cat "/proc/$pid/comm" 2>/dev/null || echo "?")
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
    echo "$now,$name,$pid,$rss" >>"$out/rss.csv"
  done
  # Samples are ~10.5 s apart and hx status takes a few seconds: start it at
  # the first sample of the last 20 s, so that one lands while the lab runs.
  if [ $now -ge $((seconds - 20)) ] && [ ! -s "$out/status.json" ]; then
    "$bin/hx" status --domain "$domain" --json >"$out/status.json" 2>/dev/null || true
  fi
  if [ $((now % 60)) -lt 10 ] && [ $now -ge 60 ]; then echo "soak: ${now} s of ${seconds} s" >&2; fi
  sleep 10
done
wait $launch || echo "soak: hx launch exited with status $? (log: $out/launch.log)"
recording="$(ls "$out"/*.mcap 2>/dev/null | head -n 1)"
[ -n "$recording" ] || { echo "soak: no recording in $out" >&2; exit 1; }
info_status=0
"$bin/hx" info "$recording" --json >"$out/info.json" || info_status=$?
python3 - "$out" "$info_status" <<'PY'
import csv, json, sys, collections
out, info_status = sys.argv[1], int(sys.argv[2])
verdict = []
rss = collections.defaultdict(list)
for row in csv.DictReader(open(f"{out}/rss.csv")):
    rss[(row["process"], row["pid"])].append((int(row["elapsed_s"]), int(row["rss_kb"])))
print("\n## resident memory (sampled every 10 s; growth after the first 60 s)")
print("| process | samples | RSS at 60 s | RSS at the end | max - min after 60 s | pass (<= 1 MB) |")
print("|---|---|---|---|---|---|")
for (name, pid), samples in sorted(rss.items()):
    warm = [kb for t, kb in samples if t >= 60]
    if len(warm) < 2:
        continue
    growth = max(warm) - min(warm)
    ok = growth <= 1024
    verdict.append(ok)
    print(f"| {name} | {len(warm)} | {warm[0] / 1024:.1f} MB | {warm[-1] / 1024:.1f} MB | {growth} kB | {'yes' if ok else 'NO'} |")
try:
    status = json.load(open(f"{out}/status.json"))
except Exception:
    status = []
print("\n## components at the end (hx status)")
if not status:
    print("hx status was not captured (no reply before the lab stopped): no figures below")
print("| component | rate (Hz) | deadline misses | input deadline misses | timeouts / stale | values |")
print("|---|---|---|---|---|---|")
for c in sorted(status, key=lambda c: c.get("component", "")):
    values = c.get("values", {})
    if isinstance(values, list):
        values = {v.get("name"): v.get("value") for v in values}
    timeouts = {k: v for k, v in values.items() if "timeout" in k or "stale" in k}
    rest = {k: v for k, v in values.items() if "latency" in k or k in ("dropped", "seq_missing", "infeasible")}
    print(f"| {c.get('component')} | {c.get('rate_hz', 0):.1f} | {c.get('deadline_misses')} | "
          f"{c.get('input_deadline_misses')} | {timeouts} | {rest} |")
info = json.load(open(f"{out}/info.json"))
print(f"\n## recording: {info['file']}")
print(f"hx info: ok={info['ok']} indexed={info['indexed']} messages={info['messages']} "
      f"duration={info['duration_s']:.1f} s diagnostics={len(info['diagnostics'])} (exit {info_status})")
verdict.append(info["ok"] and not info["diagnostics"] and info_status == 0)
print("| topic | QoS | messages | rate (Hz) | seq gaps | missing |")
print("|---|---|---|---|---|---|")
for t in info["topics"]:
    gaps, missing = t.get("seq_gaps", "-"), t.get("seq_missing", "-")
    reliable = "RELIABLE" in t.get("qos", "").upper()
    if reliable and isinstance(gaps, int) and gaps > 0:
        verdict.append(False)
    print(f"| {t['topic']} | {t.get('qos', '-')} | {t['messages']} | {t['rate_hz']:.1f} | {gaps} | {missing} |")
print(f"\n# soak {'PASSED' if all(verdict) else 'FAILED'}: memory flat, recording ok, no gap on a reliable topic")
sys.exit(0 if all(verdict) else 1)
PY
