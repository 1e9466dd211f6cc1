#!/usr/bin/env bash
# 1 kHz ping-pong between two processes: round-trip p50 / p99 / p99.9 of
#   how a node wakes for its input (hx_probe --wake), with data-sharing:
#     listener  the answer is written inside on_data_available (hx components)
#     waitset   a WaitSet with a ReadCondition wakes the node's own thread
#     thread    the listener signals a condition variable the node's thread waits on
#   and the transports, answering in the listener:
#     shared-memory transport (hx_loopback, data-sharing off)
#     UDP loopback (hx_udp_loopback, data-sharing off)
#   and, in the same run, the machine's anchors:
#     the bare Fast DDS 2.9 pair that answers inside on_data_available,
#       data-sharing, best effort, keep-last 1 (../shared/dds/anchor, built
#       into BUILD_DIR/anchor; domain 91): the floor hx_probe is compared with;
#     Cyclone DDS's ddsperf ping-pong on loopback at 1 kHz (Debian
#       cyclonedds-tools, benchmark only).
#   The Fast DDS pair runs for cases of 5 s or more (not in the 1 s smoke
#   test: it builds a program and uses a fixed domain).
# Usage: bench/dds_latency.sh [BUILD_DIR] [SECONDS_PER_CASE]
set -euo pipefail
build="${1:-build}"
seconds="${2:-20}"
bin="$build/bin"
[ -x "$bin/hx_probe" ] || { echo "dds_latency: $bin/hx_probe not built (cmake --build $build --target hx_probe)" >&2; exit 2; }
domain=70
run_case() {  # participant profile, wake, extra flag
  local profile="$1" wake="$2" flag="$3"
  domain=$((domain + 1))
  HX_DOMAIN=$domain "$bin/hx_probe" pong --dds-participant "$profile" --wake "$wake" $flag --log-level warn &
  local pong=$!
  HX_DOMAIN=$domain "$bin/hx_probe" ping --dds-participant "$profile" --wake "$wake" $flag --rate 1000 \
    --count $((seconds * 1000)) --log-level warn
  kill -TERM $pong; wait $pong || true
}
echo "# DDS round trip, 1 kHz, ${seconds} s per case, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
run_case hx_loopback listener ""
run_case hx_loopback waitset ""
run_case hx_loopback thread ""
run_case hx_loopback listener --no-data-sharing
run_case hx_udp_loopback listener --no-data-sharing
anchor_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/../shared/dds/anchor"
if [ "$seconds" -ge 5 ] && [ -x "$anchor_dir/build.sh" ] && command -v fastddsgen >/dev/null 2>&1; then
  [ -x "$build/anchor/pingpong" ] || "$anchor_dir/build.sh" "$build/anchor" >/dev/null
  echo "# anchor: the bare Fast DDS pair, data-sharing, answering in on_data_available (../shared/dds/anchor)"
  "$build/anchor/pingpong" pong ds $((seconds + 4)) >/dev/null &
  pong=$!
  sleep 1
  "$build/anchor/pingpong" ping ds "$seconds"
  wait $pong 2>/dev/null || true
else
  echo "# anchor: the bare Fast DDS pair not run (cases under 5 s, or no ../shared/dds/anchor or fastddsgen)"
fi
if command -v ddsperf >/dev/null 2>&1; then
  config="$(mktemp /tmp/hx-cyclone.XXXXXX.xml)"
  cat >"$config" <<'XML'
<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>
XML
  export CYCLONEDDS_URI="file://$config"
  ddsperf -D $((seconds + 2)) -u pong >/dev/null 2>&1 &
  pong=$!
  sleep 1
  echo "# anchor: ddsperf -u ping 1000Hz (round trip per 1 s window: 50% 90% 99%)"
  ddsperf -D "$seconds" -u ping 1000Hz 2>&1 | grep -E " 50% " | sed -E 's/.*(50% [0-9.]+us).*(90% [0-9.]+us).*(99% [0-9.]+us).*/\1 \2 \3/'
  wait $pong 2>/dev/null || true
  rm -f "$config"
else
  echo "# anchor: ddsperf not installed (apt-get install cyclonedds-tools)"
fi
