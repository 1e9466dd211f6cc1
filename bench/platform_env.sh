#!/usr/bin/env bash
# The platform loop (sim cable gateway → tension solver → environment) with
# each environment in turn, one after the other in one run, and the cable
# gateway's own figures for each (hx status --json near the end of each
# case): the platform answer (state k -> the command answering k), the
# haptic chain (state k -> the command carrying the environment's wrench
# for k), stale cycles (no fresh answer in time) and command timeouts.
# The cases:
#   cpp         hx_demo_environment (config/deploy/platform_demo.yaml)
#   python      examples/python/virtual_wall.py, the same walls, taking in
#               its main thread (config/deploy/platform_python.yaml); also
#               its own work per answer
#   pycallback  the same, answering in a subscription callback
#   pydirect    the same, answering in a direct callback (the middleware's thread)
#   static      hx_demo_environment with the world's scene configuration and
#               no world (config/deploy/platform_world_static.yaml)
#   world       the same with hx_world's box in the loop (--world;
#               config/deploy/platform_world.yaml); also hx_world's step time
# Usage: bench/platform_env.sh [BUILD_DIR] [SECONDS] [ROUNDS] [CASES]
#   CASES: a space-separated list (default "cpp python pycallback"; the
#   world against the static scene: "static world").
#   HX_DOMAIN (default 162); PY_PRIORITY (default 20: the Python process at
#   SCHED_FIFO 20, the C++ environment's priority; 0: normal scheduling).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
seconds="${2:-30}"
rounds="${3:-1}"
cases="${4:-cpp python pycallback}"
bin="$build/bin"
python=/usr/bin/python3
for b in hx hx_cable_gateway hx_tension_solver hx_demo_environment hx_world; do
  [ -x "$bin/$b" ] || { echo "platform_env: $bin/$b not built (cmake --build $build)" >&2; exit 2; }
done
case " $cases " in *" python "*|*" pycallback "*|*" pydirect "*)
  [ -f "$build/python/hx/__init__.py" ] || { echo "platform_env: $build/python/hx not built (cmake --build $build --target hx_python)" >&2; exit 2; } ;;
esac
for c in $cases; do
  case "$c" in cpp|python|pycallback|pydirect|static|world) ;; *) echo "platform_env: unknown case '$c' (cpp, python, pycallback, pydirect, static, world)" >&2; exit 2 ;; esac
done
domain="${HX_DOMAIN:-162}"
priority="${PY_PRIORITY:-20}"
out="$(mktemp -d /tmp/hx-platform-env.XXXXXX)"
export PYTHONPATH="$build/python${PYTHONPATH:+:$PYTHONPATH}"
at=$((seconds > 8 ? seconds - 4 : seconds / 2))
early=$((seconds >= 14 ? 6 : 0))  # a first status there: the stale cycles between the two, past every start-up
sleep_until() { local t; t=$(awk -v s="$1" -v a="$2" -v n="$(date +%s.%N)" 'BEGIN { d = s + a - n; print (d > 0 ? d : 0) }'); sleep "$t"; }
echo "# platform_env: the platform loop with each of: ${cases}; ${seconds} s each, ${rounds} round(s), $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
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
  local started; started=$(date +%s.%N)
  if [ "$early" -gt 0 ]; then
    sleep_until "$started" "$early"
    "$bin/hx" status --domain "$domain" --json >"$out/$name.early.json" || true
  fi
  sleep_until "$started" "$at"
  "$bin/hx" status --domain "$domain" --json >"$out/$name.status.json" || true
  wait $launch || { echo "platform_env: hx launch failed (log: $out/$name.launch.log)" >&2; exit 1; }
  if [ -n "$env_pid" ]; then wait "$env_pid" || { echo "platform_env: the Python environment failed ($out/$name.python.log)" >&2; exit 1; }; fi
}

for round in $(seq 1 "$rounds"); do
  for c in $cases; do
    case "$c" in
      cpp) run_case "cpp_$round" "$here/config/deploy/platform_demo.yaml" ;;
      python) run_case "python_$round" "$here/config/deploy/platform_python.yaml" python ;;
      pycallback) run_case "pycallback_$round" "$here/config/deploy/platform_python.yaml" python --callback ;;
      pydirect) run_case "pydirect_$round" "$here/config/deploy/platform_python.yaml" python --direct ;;
      static) run_case "static_$round" "$here/config/deploy/platform_world_static.yaml" ;;
      world) run_case "world_$round" "$here/config/deploy/platform_world.yaml" ;;
    esac
  done
done

"$python" - "$out" "$rounds" "$at" "${chrt_cmd[*]:-normal scheduling}" "$cases" "$early" <<'PY'
import json, os, sys
out, rounds, at, sched, cases, early = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5].split(), int(sys.argv[6])
def component(path, name):
    for c in json.load(open(path)):
        if c["component"] == name:
            return c["values"]
    return {}
def gateway(path):
    return component(path, "cable_gateway")
print(f"## cable_gateway at {at} s (hx status --json); Python environment: {sched}")
print(f"## stale cycles: the last status window's permille, from {early} s to {at} s (a count), and since the start (a count)"
      if early else "## stale cycles: the last status window's permille, and since the start (a count)")
print("| environment | round | platform answer p50 / p99 | haptic chain p50 / p99 | stale cycles | command timeouts | the environment's own |")
print("|---|---|---|---|---|---|---|")
labels = {"cpp": "C++ hx_demo_environment", "python": "Python virtual_wall.py (take in the main thread)",
          "pycallback": "Python virtual_wall.py --callback (the subscription's thread)",
          "pydirect": "Python virtual_wall.py --direct (the middleware's thread)",
          "static": "hx_demo_environment, the world's scene, no world", "world": "the same with hx_world's box (--world)"}
for r in range(1, rounds + 1):
    for name in cases:
        status = f"{out}/{name}_{r}.status.json"
        v = gateway(status)
        g = lambda k: v.get(k, float("nan"))
        steady = ""
        if early and os.path.exists(f"{out}/{name}_{r}.early.json"):
            e = gateway(f"{out}/{name}_{r}.early.json")
            steady = f"{g('stale_cycles') - e.get('stale_cycles', float('nan')):.0f} from {early} s, "
        own = ""
        if name in ("python", "pycallback", "pydirect"):
            p = json.loads(open(f"{out}/{name}_{r}.python.json").read().strip().splitlines()[-1])
            own = (f"work per answer {p['python_work_p50_us']} / {p['python_work_p99_us']} µs, of which publish "
                   f"{p.get('publish_p50_us')} / {p.get('publish_p99_us')} µs ({p['answered']} answers, "
                   f"{p['contact_cycles']} in contact)")
        elif name == "world":
            w, e = component(status, "world"), component(status, "demo_environment")
            own = (f"hx_world step p50 / p99 {w.get('step_work_p50_us', float('nan')):.1f} / "
                   f"{w.get('step_work_p99_us', float('nan')):.1f} µs; world_live {e.get('world_live', float('nan')):.0f}, "
                   f"world_losses {e.get('world_losses', float('nan')):.0f}")
        print(f"| {labels[name]} | {r} "
              f"| {g('answer_latency_p50_us'):.0f} / {g('answer_latency_p99_us'):.0f} µs "
              f"| {g('haptic_latency_p50_us'):.0f} / {g('haptic_latency_p99_us'):.0f} µs "
              f"| {g('stale_permille'):.1f} ‰ ({steady}{g('stale_cycles'):.0f} since the start) | {g('command_timeouts'):.0f} | {own} |")
PY
echo "# logs: $out"
