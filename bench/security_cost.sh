#!/usr/bin/env bash
# What DDS Security costs, side by side in one run (docs/performance.md):
#   1. the DDS round trip at 1 kHz between two processes (hx_probe ping/pong,
#      answered in the listener, best effort): security off with data-sharing
#      (the default of an unsecured lab), off without data-sharing (the
#      shared-memory transport: what a protected endpoint falls back to),
#      encrypted with signed submessages (the default), the payload only
#      encrypted (--protection payload) and signed only (--protection sign);
#   2. the platform and glove loops of the simulated lab (sim_lab.yaml): the
#      gateways' answer latencies (hx status), security off, encrypt, payload.
# The security directories are made in a temporary folder and removed after.
# Usage: bench/security_cost.sh [BUILD_DIR] [SECONDS_PER_CASE] [LAB_SECONDS]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
seconds="${2:-20}"
lab_seconds="${3:-40}"
bin="$build/bin"
for b in hx hx_probe hx_cable_gateway hx_tension_solver hx_scene_service hx_lookup_service hx_dexmo_gateway hx_frames; do
  [ -x "$bin/$b" ] || { echo "security_cost: $bin/$b not built (cmake --build $build)" >&2; exit 2; }
done
out="$(mktemp -d /tmp/hx-security-cost.XXXXXX)"
trap 'rm -rf "$out"' EXIT
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$here/config/dds/hx_profiles.xml}"
for protection in encrypt payload sign; do
  "$bin/hx" security init "$out/$protection" --protection "$protection" 2>/dev/null
  for id in probe cable_gateway tension_solver scene_service lookup_service dexmo_gateway frames observer; do
    "$bin/hx" security add "$out/$protection" "$id" --role "$id" 2>/dev/null
  done
done
echo "# DDS Security cost, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
echo "## DDS round trip, 1 kHz, ${seconds} s per case (hx_probe ping/pong, listener)"
domain=150
round_trip() {  # label, security dir ("" = off), extra flag
  local label="$1" dir="$2" flag="$3" secure=()
  domain=$((domain + 1))
  [ -n "$dir" ] && secure=(--security "$dir" --identity probe)
  fastdds shm clean >/dev/null 2>&1 || true
  HX_DOMAIN=$domain "$bin/hx_probe" pong --dds-participant hx_loopback --wake listener $flag "${secure[@]}" \
    --log-level warn &
  local pong=$!
  printf '%-34s ' "$label"
  HX_DOMAIN=$domain "$bin/hx_probe" ping --dds-participant hx_loopback --wake listener $flag "${secure[@]}" \
    --rate 1000 --count $((seconds * 1000)) --log-level warn
  kill -TERM $pong; wait $pong || true
}
round_trip "off, data-sharing" "" ""
round_trip "off, shared-memory transport" "" --no-data-sharing
round_trip "encrypt (the default)" "$out/encrypt" --no-data-sharing
round_trip "payload (payload encrypted only)" "$out/payload" --no-data-sharing
round_trip "sign (signed, not encrypted)" "$out/sign" --no-data-sharing

echo "## simulated lab (config/deploy/sim_lab.yaml), ${lab_seconds} s each; hx status $((lab_seconds - 8)) s in"
status_value() {  # file, component, value name
  grep -E "^$2 " "$1" | grep -oE "$3=[^ ]+" | head -n 1 | cut -d= -f2
}
lab() {  # label, security dir ("" = off)
  local label="$1" dir="$2" secure=()
  domain=$((domain + 1))
  [ -n "$dir" ] && secure=(--security "$dir")
  fastdds shm clean >/dev/null 2>&1 || true
  "$bin/hx" launch "$here/config/deploy/sim_lab.yaml" --domain $domain --duration "$lab_seconds" "${secure[@]}" \
    >"$out/launch-$domain.log" 2>&1 &
  local launch=$!
  sleep $((lab_seconds - 8))
  "$bin/hx" status --domain $domain --timeout 6 "${secure[@]}" >"$out/status-$domain.txt" 2>&1 || true
  # CPU of each node (hx launch's children) since it started: ps's lifetime
  # average, so the scene service's load is in its figure.
  local cpu
  cpu="$(ps -o pcpu=,args= --ppid "$launch" |
         awk '{n = split($2, p, "/"); name = p[n]; sub(/^hx_/, "", name); printf "%s%s %s%%", (NR > 1 ? ", " : ""), name, $1}')"
  wait $launch || { echo "security_cost: hx launch failed:"; tail -n 20 "$out/launch-$domain.log"; return 1; }
  value() { status_value "$out/status-$domain.txt" "$1" "$2"; }
  printf '%-10s platform: answer p50 %s us, p99 %s us, stale %s permille, haptic chain p50 %s us; glove: answer p50 %s us, p99 %s us; components %s\n' \
    "$label" "$(value cable_gateway answer_latency_p50_us)" "$(value cable_gateway answer_latency_p99_us)" \
    "$(value cable_gateway stale_permille)" "$(value cable_gateway haptic_latency_p50_us)" \
    "$(value dexmo_gateway answer_latency_p50_us)" "$(value dexmo_gateway answer_latency_p99_us)" \
    "$(($(wc -l <"$out/status-$domain.txt") - 1))"
  printf '%-10s CPU: %s\n' "" "$cpu"
}
lab "off" ""
lab "encrypt" "$out/encrypt"
lab "payload" "$out/payload"
