#!/usr/bin/env bash
# A recording into arrays: hx.Recording(FILE).dataframes() (every topic into
# a pandas DataFrame, in a fresh Python process, import included) beside
# `hx info` and `hx info --fast` on the same file, and `hx export --csv`.
# Without FILE, 40 s of the simulated lab are recorded first (hx launch
# config/deploy/sim_lab.yaml --record, domain $HX_DOMAIN or 160).
# Usage: bench/python_recording.sh [BUILD_DIR] [FILE.mcap] [REPEATS]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
file="${2:-}"
repeats="${3:-3}"
bin="$build/bin"
python=/usr/bin/python3
out="$(mktemp -d /tmp/hx-python-recording.XXXXXX)"
if [ -z "$file" ]; then
  fastdds shm clean >/dev/null 2>&1 || true
  "$bin/hx" launch "$here/config/deploy/sim_lab.yaml" --domain "${HX_DOMAIN:-160}" --record "$out" --duration 40 \
    >"$out/launch.log" 2>&1
  file="$(ls "$out"/*.mcap | head -n 1)"
fi
export PYTHONPATH="$build/python${PYTHONPATH:+:$PYTHONPATH}"
cat >"$out/frames.py" <<'PY'
import sys, time
start = time.perf_counter()
import hx
rec = hx.Recording(sys.argv[1])
frames = rec.dataframes()
elapsed = time.perf_counter() - start
print(f"{sum(len(f) for f in frames.values())} messages into {len(frames)} DataFrames "
      f"({sum(f.shape[1] for f in frames.values())} columns) in {elapsed:.2f} s")
PY
seconds() { local s e; s=$(date +%s.%N); "$@" >/dev/null; e=$(date +%s.%N); echo "$e - $s" | bc; }
echo "# python_recording: $file ($(du -h "$file" | cut -f1)), $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
"$bin/hx" info "$file" | grep -E "^(duration|messages|topics):"
for i in $(seq 1 "$repeats"); do
  echo "round $i: hx info $(seconds "$bin/hx" info "$file") s; hx info --fast $(seconds "$bin/hx" info --fast "$file") s;" \
       "hx export --csv $(seconds "$bin/hx" export "$file" --csv "$out/csv") s;" \
       "python (process, import included): $(seconds "$python" "$out/frames.py" "$file") s"
done
"$python" "$out/frames.py" "$file"
echo "# files: $out"
