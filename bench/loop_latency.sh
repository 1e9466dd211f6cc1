#!/usr/bin/env bash
# The loops' latencies in the running simulated lab, with the recorder on:
#   1. the components' own figures (hx status near the end of the run:
#      cable_gateway answer_latency / haptic_latency / stale_permille /
#      command_timeouts, dexmo_gateway answer_latency, ...);
#   2. the hop latencies seen by the recorder, by the seq echoes (hx_loop_latency);
#   3. the same-run anchor: Cyclone DDS's ddsperf ping-pong at 1 kHz on
#      loopback (Debian cyclonedds-tools, a benchmark-only dependency), when installed.
# Usage: bench/loop_latency.sh [BUILD_DIR] [SECONDS] [DEPLOYMENT]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
seconds="${2:-40}"
deployment="${3:-$here/config/deploy/sim_lab.yaml}"
bin="$build/bin"
for b in hx hx_loop_latency hx_recorder; do
  [ -x "$bin/$b" ] || { echo "loop_latency: $bin/$b not built (cmake --build $build)" >&2; exit 2; }
done
out="$(mktemp -d /tmp/hx-loop-latency.XXXXXX)"
domain="${HX_DOMAIN:-60}"
echo "# loop latency: $(basename "$deployment"), ${seconds} s, recorder on, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
fastdds shm clean >/dev/null 2>&1 || true
"$bin/hx" launch "$deployment" --domain "$domain" --record "$out" --duration "$seconds" >"$out/launch.log" 2>&1 &
launch=$!
sleep $((seconds > 8 ? seconds - 4 : seconds / 2))
echo "## hx status at $((seconds > 8 ? seconds - 4 : seconds / 2)) s"
"$bin/hx" status --domain "$domain" || true
wait $launch || { echo "loop_latency: hx launch failed (log: $out/launch.log)" >&2; exit 1; }
recording="$(ls "$out"/*.mcap | head -n 1)"
echo "## hops seen by the recorder ($recording)"
"$bin/hx_loop_latency" "$recording"
if command -v ddsperf >/dev/null 2>&1; then
  cat >"$out/cyclone.xml" <<'XML'
<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>
XML
  echo "## anchor: ddsperf ping-pong, 1 kHz, loopback, best effort (round trip; last 5 one-second windows)"
  export CYCLONEDDS_URI="file://$out/cyclone.xml"
  ddsperf -D 12 -u pong >/dev/null 2>&1 &
  pong=$!
  sleep 1
  ddsperf -D 10 -u ping 1000Hz 2>&1 | grep -E " 50% " | tail -n 5 | sed -E 's/.*(50% [0-9.]+us).*(90% [0-9.]+us).*(99% [0-9.]+us).*/\1 \2 \3/'
  wait $pong 2>/dev/null || true
else
  echo "## anchor: ddsperf not installed (apt-get install cyclonedds-tools)"
fi
echo "# recording and logs: $out"
