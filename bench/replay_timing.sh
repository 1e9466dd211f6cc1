#!/usr/bin/env bash
# Replay timing error of `hx replay` against the recorded timestamps, beside
# the machine's floor (replay_timing_floor: the same wait, no file, no DDS),
# interleaved in one run so that both see the same machine.
#   1. records a 1 kHz best-effort stream for SECONDS (hx_probe + hx record);
#   2. ROUNDS times: hx replay --priority 0 (normal scheduling), floor, then
#      hx replay with its default (SCHED_FIFO 10 when permitted), floor likewise.
# Usage: bench/replay_timing.sh [BUILD_DIR] [ROUNDS] [SECONDS]
# The error is |wake-up time - due time| of each message; due = replay start +
# (log_time - first log_time). p50 / p99 / p99.9 / max in microseconds.
set -euo pipefail
build="${1:-build}"
rounds="${2:-5}"
seconds="${3:-6}"
bin="$build/bin"
for tool in hx hx_probe replay_timing_floor; do
  [ -x "$bin/$tool" ] || { echo "replay_timing: $bin/$tool not built (cmake --build $build --target $tool)" >&2; exit 2; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export HX_DOMAIN="${HX_DOMAIN:-78}"
echo "# replay timing, 1 kHz stream, $rounds rounds, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)" >&2
"$bin/hx_probe" publish --topic hx/demo/signal --rate 1000 --duration $((seconds + 3)) --log-level warn &
publisher=$!
sleep 1
"$bin/hx" record -o "$work/stream.mcap" --topics hx/demo/signal --duration "$seconds" -q
wait "$publisher" || true
field() { sed -n "s/.*\"$1\":\([0-9.]*\).*/\1/p" "$2"; }
printf '%-22s %5s %9s %9s %9s %9s\n' case round p50_us p99_us p999_us max_us
: > "$work/p99.txt"
for round in $(seq 1 "$rounds"); do
  for priority in 0 10; do
    name="normal"; [ "$priority" -gt 0 ] && name="fifo$priority"
    "$bin/hx" replay "$work/stream.mcap" --wait-readers 0 --priority "$priority" -q \
      --timing-report "$work/replay.json"
    "$bin/replay_timing_floor" --seconds "$seconds" --priority "$priority" > "$work/floor.json"
    for kind in replay floor; do
      f="$work/$kind.json"
      printf '%-22s %5s %9s %9s %9s %9s\n' "$kind/$name" "$round" "$(field p50_us "$f")" \
        "$(field p99_us "$f")" "$(field p999_us "$f")" "$(field max_us "$f")"
      echo "$kind/$name $(field p99_us "$f")" >> "$work/p99.txt"
    done
  done
done
# Per case over the rounds: median p99 and how many rounds had p99 <= 100 us.
echo "# summary over $rounds rounds: median p99, rounds with p99 <= 100 us"
for c in replay/normal floor/normal replay/fifo10 floor/fifo10; do
  grep "^$c " "$work/p99.txt" | cut -d' ' -f2 | sort -g | awk -v c="$c" '{v[NR]=$1; if ($1 <= 100) ok++}
    END {m=(NR%2)?v[(NR+1)/2]:(v[NR/2]+v[NR/2+1])/2; printf "%-14s median p99 %8.2f us, p99 <= 100 us in %d of %d rounds\n", c, m, ok, NR}'
done
