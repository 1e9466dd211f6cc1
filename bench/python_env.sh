#!/usr/bin/env bash
# The platform loop with its environment in C++ (hx_demo_environment) and
# then in Python (examples/python/virtual_wall.py, the same walls: taking
# in its main thread, then answering in a callback), one after the other
# in one run, and the cable gateway's own figures for each
# (hx status --json near the end of each case): the platform answer (state
# k -> the command answering k), the haptic chain (state k -> the command
# carrying the environment's wrench for k), stale cycles (no fresh answer in
# time) and command timeouts; for Python also its own work per answer.
# Usage: bench/python_env.sh [BUILD_DIR] [SECONDS] [ROUNDS]
#   HX_DOMAIN (default 162); PY_PRIORITY (default 20: the Python process at
#   SCHED_FIFO 20, the C++ environment's priority; 0: normal scheduling).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
seconds="${2:-30}"
rounds="${3:-1}"
bin="$build/bin"
python=/usr/bin/python3
for b in hx hx_cable_gateway hx_tension_solver hx_demo_environment; do
  [ -x "$bin/$b" ] || { echo "python_env: $bin/$b not built (cmake --build $build)" >&2; exit 2; }
done
[ -f "$build/python/hx/__init__.py" ] || { echo "python_env: $build/python/hx not built (cmake --build $build --target hx_python)" >&2; exit 2; }
domain="${HX_DOMAIN:-162}"
priority="${PY_PRIORITY:-20}"
out="$(mktemp -d /tmp/hx-python-env.XXXXXX)"
export PYTHONPATH="$build/python${PYTHONPATH:+:$PYTHONPATH}"
at=$((seconds > 8 ? seconds - 4 : seconds / 2))
echo "# python_env: platform loop, C++ then Python environment, ${seconds} s each, ${rounds} round(s), $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
chrt_cmd=()
if [ "$priority" -gt 0 ] && chrt -f "$priority" true 2>/dev/null; then chrt_cmd=(chrt -f "$priority"); fi

run_case() {  # NAME DEPLOYMENT [python [SCRIPT_ARGS...]]
  local name="$1" deployment="$2" with_python="${3:-}"
  shift 3 2>/dev/null || shift $#
  fastdds shm clean >/dev/null 2>&1 || true
  "$bin/hx" launch "$deployment" --domain "$domain" --duration "$seconds" >"$out/$name.launch.log" 2>&1 &
  local launch=$! env_pid=""
  if [ -n "$with_python" ]; then
    "${chrt_cmd[@]}" "$python" "$here/examples/python/virtual_wall.py" --domain "$domain" --duration "$((seconds - 1))" "$@" \
      >"$out/$name.python.json" 2>"$out/$name.python.log" &
    env_pid=$!
  fi
  sleep "$at"
  "$bin/hx" status --domain "$domain" --json >"$out/$name.status.json" || true
  wait $launch || { echo "python_env: hx launch failed (log: $out/$name.launch.log)" >&2; exit 1; }
  if [ -n "$env_pid" ]; then wait "$env_pid" || { echo "python_env: the Python environment failed ($out/$name.python.log)" >&2; exit 1; }; fi
}

for round in $(seq 1 "$rounds"); do
  run_case "cpp_$round" "$here/config/deploy/platform_demo.yaml"
  run_case "python_$round" "$here/config/deploy/platform_python.yaml" python
  run_case "pycallback_$round" "$here/config/deploy/platform_python.yaml" python --callback
done

"$python" - "$out" "$rounds" "$at" "${chrt_cmd[*]:-normal scheduling}" <<'PY'
import json, sys
out, rounds, at, sched = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
def gateway(path):
    for c in json.load(open(path)):
        if c["component"] == "cable_gateway":
            return c["values"]
    return {}
print(f"## cable_gateway at {at} s (hx status --json); Python environment: {sched}")
print("| environment | round | platform answer p50 / p99 | haptic chain p50 / p99 | stale cycles | command timeouts | Python's work per answer p50 / p99 |")
print("|---|---|---|---|---|---|---|")
for r in range(1, rounds + 1):
    for name in ("cpp", "python", "pycallback"):
        v = gateway(f"{out}/{name}_{r}.status.json")
        g = lambda k: v.get(k, float("nan"))
        work = ""
        if name != "cpp":
            p = json.loads(open(f"{out}/{name}_{r}.python.json").read().strip().splitlines()[-1])
            work = (f"{p['python_work_p50_us']} / {p['python_work_p99_us']} µs, of which publish {p.get('publish_p50_us')} / "
                    f"{p.get('publish_p99_us')} µs ({p['answered']} answers, {p['contact_cycles']} in contact)")
        label = {"cpp": "C++ hx_demo_environment", "python": "Python virtual_wall.py (take in the main thread)",
                 "pycallback": "Python virtual_wall.py --callback (the subscription's thread)"}[name]
        print(f"| {label} | {r} "
              f"| {g('answer_latency_p50_us'):.0f} / {g('answer_latency_p99_us'):.0f} µs "
              f"| {g('haptic_latency_p50_us'):.0f} / {g('haptic_latency_p99_us'):.0f} µs "
              f"| {g('stale_permille'):.1f} ‰ ({g('stale_cycles'):.0f}) | {g('command_timeouts'):.0f} | {work} |")
PY
echo "# logs: $out"
