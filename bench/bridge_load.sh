#!/usr/bin/env bash
# What hx bridge costs the loops (issue 15, docs/performance.md): the
# simulated lab (config/deploy/sim_lab.yaml) alone, and with hx bridge
# serving two Foxglove clients that subscribe to every topic at full rate
# (bench/bridge_load_client.mjs), alternated A B A B in one run so that the
# machine's noise falls on both. Per case, from hx status LAB_SECONDS - 8 s
# in: the platform's answer latency (cable gateway: state published ->
# command answering it arrives) p50/p99, its stale commands, the deadline
# misses of the 1 kHz loop and of the solver, the glove's answer latency;
# with the bridge, what each client received.
# Usage: bench/bridge_load.sh [BUILD_DIR] [LAB_SECONDS] [ROUNDS]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
lab_seconds="${2:-40}"
rounds="${3:-2}"
bin="$build/bin"
for b in hx hx_bridge hx_cable_gateway hx_tension_solver hx_scene_service hx_lookup_service hx_dexmo_gateway hx_frames; do
  [ -x "$bin/$b" ] || { echo "bridge_load: $bin/$b not built (cmake --build $build)" >&2; exit 2; }
done
[ -d "$here/tests/bridge_client/node_modules/@foxglove/ws-protocol" ] ||
  { echo "bridge_load: npm packages missing: deploy/install-deps" >&2; exit 2; }
out="$(mktemp -d /tmp/hx-bridge-load.XXXXXX)"
trap 'rm -rf "$out"' EXIT
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$here/config/dds/hx_profiles.xml}"
echo "# hx bridge load, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ); sim_lab ${lab_seconds} s per case, hx status $((lab_seconds - 8)) s in"
domain=160
port=18765
case_run() {  # label, clients (0: no bridge)
  local label="$1" clients="$2" bridge="" pids=()
  domain=$((domain + 1))
  port=$((port + 1))
  fastdds shm clean >/dev/null 2>&1 || true
  "$bin/hx" launch "$here/config/deploy/sim_lab.yaml" --domain $domain --duration "$lab_seconds" \
    >"$out/launch-$domain.log" 2>&1 &
  local launch=$!
  if [ "$clients" -gt 0 ]; then
    HX_DOMAIN=$domain "$bin/hx_bridge" --port $port --log-level warn >"$out/bridge-$domain.log" 2>&1 &
    bridge=$!
    sleep 4
    for k in $(seq "$clients"); do
      node "$here/bench/bridge_load_client.mjs" --url "ws://127.0.0.1:$port" --seconds $((lab_seconds - 10)) \
        >"$out/client-$domain-$k.json" 2>&1 &
      pids+=($!)
    done
  fi
  sleep $((lab_seconds - 8 - (clients > 0 ? 4 : 0)))
  "$bin/hx" status --domain $domain --timeout 4 --json >"$out/status-$domain.json" 2>/dev/null || true
  for p in "${pids[@]}"; do wait "$p" || true; done
  [ -n "$bridge" ] && { kill -INT "$bridge"; wait "$bridge" || true; }
  wait $launch || { echo "bridge_load: hx launch failed:"; tail -n 20 "$out/launch-$domain.log"; return 1; }
  node -e '
    const s = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const by = Object.fromEntries(s.map((c) => [c.component, c]));
    const v = (c, k) => (by[c] && by[c].values && by[c].values[k] !== undefined ? by[c].values[k] : "-");
    const m = (c) => (by[c] ? by[c].deadline_misses : "-");
    console.log(`${process.argv[2].padEnd(22)} platform: answer p50 ${v("cable_gateway", "answer_latency_p50_us")} us, p99 ${v("cable_gateway", "answer_latency_p99_us")} us, stale ${v("cable_gateway", "stale_permille")} permille, deadline misses gateway ${m("cable_gateway")} solver ${m("tension_solver")}; glove: answer p50 ${v("dexmo_gateway", "answer_latency_p50_us")} us`);
  ' "$out/status-$domain.json" "$label"
  for f in "$out"/client-$domain-*.json; do
    [ -e "$f" ] && printf '%-22s client: %s\n' "" "$(tail -n 1 "$f")"
  done
  return 0
}
for r in $(seq "$rounds"); do
  case_run "lab alone ($r)" 0
  case_run "bridge, 2 clients ($r)" 2
done
