#!/usr/bin/env bash
# 1 kHz ping-pong between two processes: round-trip p50 / p99 / p99.9 for
#   data-sharing (hx_loopback, data_sharing AUTOMATIC),
#   shared-memory transport (hx_loopback, data-sharing off),
#   UDP loopback (hx_udp_loopback, data-sharing off).
# Usage: bench/dds_latency.sh [BUILD_DIR] [SECONDS_PER_CASE]
set -euo pipefail
build="${1:-build}"
seconds="${2:-20}"
bin="$build/bin"
[ -x "$bin/hx_probe" ] || { echo "dds_latency: $bin/hx_probe not built (cmake --build $build --target hx_probe)" >&2; exit 2; }
domain=70
run_case() {  # participant profile, extra flag
  local profile="$1" flag="$2"
  domain=$((domain + 1))
  HX_DOMAIN=$domain "$bin/hx_probe" pong --dds-participant "$profile" $flag --log-level warn &
  local pong=$!
  HX_DOMAIN=$domain "$bin/hx_probe" ping --dds-participant "$profile" $flag --rate 1000 \
    --count $((seconds * 1000)) --log-level warn
  kill -TERM $pong; wait $pong || true
}
echo "# DDS round trip, 1 kHz, ${seconds} s per case, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
run_case hx_loopback ""
run_case hx_loopback --no-data-sharing
run_case hx_udp_loopback --no-data-sharing
