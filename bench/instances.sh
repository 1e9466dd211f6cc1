#!/usr/bin/env bash
# What each device costs (docs/performance.md, "Many devices: what each costs"):
# one hx_scene_service (the paper-scale scene of config/scenes/service.yaml)
# serving G simulated gloves (hx_dexmo_gateway + hx_lookup_service each,
# config/glove/lookup_paper_scale.yaml) and P simulated platforms
# (hx_cable_gateway + hx_tension_solver each, the mocap-driven hand of
# config/cable/gateway.yaml; hx_frames places them), for the cases
#   G0P1 G1P1 G2P1 G4P1 (gloves added to the sim lab's one platform)
#   G1P0 G2P0 G4P0      (gloves alone)
#   G1P2                (a second platform)
# Real processes on DDS domain 78 (override: HX_DOMAIN), loopback only (the
# hx_loopback profile: shared memory and UDP on 127.0.0.1). Per case, after
# the scene's load and WARMUP_S:
#   1. each process's CPU over WINDOW_S (utime + stime of /proc/PID/stat, all
#      its threads), in % of one core; the scene's also as a ratio to G1P1;
#   2. the scene's own figures (hx status, after the window: the median of 3
#      one-second status windows): curve_query and haptics p50 / p99, the
#      time of one glove's curve query and of one platform's haptic answer;
#   3. each loop's answer latency, per device (hx status, same windows):
#      lookup_service[_NAME] latency p50 / p99 (frame stamp -> glove command,
#      through the scene), cable_gateway[_NAME] answer_latency p50 / p99 and
#      stale_permille (state -> command, through the solver and the scene).
# Glove names: right, left, g3, g4; platform names: a, b. Every platform is
# where config/frames.yaml puts platform a; every hand is held at
# lookup_paper_scale.yaml's fixed pose over the book (use_platform_pose:
# false, as in the sim lab), its five fingers in contact: the same queries
# for each, so that a figure is the cost of a device, not of a pose. Other load on the
# machine (a compile) shows in the figures: /proc/loadavg is printed per case.
# Usage: bench/instances.sh [BUILD_DIR] [WINDOW_S] [WARMUP_S] [CASES...]
#   e.g. bench/instances.sh build 20 8 G1P1 G2P1
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'
  exit 0
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
window="${2:-20}"
warmup="${3:-8}"
shift $(($# > 3 ? 3 : $#))
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(G0P1 G1P1 G2P1 G4P1 G1P0 G2P0 G4P0 G1P2)
bin="$build/bin"
for b in hx hx_scene_service hx_lookup_service hx_dexmo_gateway hx_cable_gateway hx_tension_solver hx_frames; do
  [ -x "$bin/$b" ] || { echo "instances: $bin/$b not built (cmake --build $build)" >&2; exit 2; }
done
export HX_DOMAIN="${HX_DOMAIN:-78}"
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$here/config/dds/hx_profiles.xml}"
out="$(mktemp -d /tmp/hx-instances.XXXXXX)"
gloves_all=(right left g3 g4)
platforms_all=(a b)
ticks="$(getconf CLK_TCK)"
pids=()
names=()
stop_all() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  pids=()
  names=()
}
trap stop_all EXIT
start() {  # label, program, args...
  local label="$1"
  shift
  "$bin/$1" "${@:2}" --log-level warn >"$out/$case-$label.log" 2>&1 &
  pids+=($!)
  names+=("$label")
}
cpu_ticks() {  # pid: utime + stime
  awk '{print $14 + $15}' "/proc/$1/stat" 2>/dev/null || echo 0
}
# The frame tree: every platform where config/frames.yaml puts platform a,
# every glove's palm on effector a as palm_right is there (read by a lookup
# only with use_platform_pose: true).
frames_file="$out/frames.yaml"
{
  echo "transforms:"
  for p in "${platforms_all[@]}"; do echo "  - {parent: world, child: platform_$p, position: [0.0, 0.0, 0.25]}"; done
  for g in "${gloves_all[@]}"; do
    echo "  - {parent: effector_a, child: palm_$g, position: [0.0, -0.04, 0.02]}"
  done
} >"$frames_file"

echo "# many devices, one scene: ${window} s CPU window after ${warmup} s, domain $HX_DOMAIN, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
printf '%-5s %-8s %9s %7s %22s %22s  %s\n' "case" "loadavg" "scene CPU" "x G1P1" "curve_query p50/p99 us" "haptics p50/p99 us" \
  "per device: answer latency p50/p99 us (stale permille), CPU % of a core"
base_scene_cpu=""
for case in "${cases[@]}"; do
  [[ "$case" =~ ^G([0-9]+)P([0-9]+)$ ]] || { echo "instances: bad case '$case' (GnPm)" >&2; exit 2; }
  ng="${BASH_REMATCH[1]}" np="${BASH_REMATCH[2]}"
  gloves=("${gloves_all[@]:0:$ng}")
  platforms=("${platforms_all[@]:0:$np}")
  fastdds shm clean >/dev/null 2>&1 || true
  glove_list="$(IFS=,; echo "${gloves[*]:-right}")"
  platform_list="$(IFS=,; echo "${platforms[*]:-a}")"
  # A case without gloves (platforms) gives the scene the default one, which nobody feeds.
  start scene hx_scene_service --gloves "$glove_list" --platforms "$platform_list"
  sleep 4  # the paper-scale scene loads in about 2.3 s, before DDS starts
  [ "$np" -gt 0 ] && start frames hx_frames --config "$frames_file"
  for p in "${platforms[@]}"; do
    start "solver_$p" hx_tension_solver --platform "$p"
    start "cable_$p" hx_cable_gateway --platform "$p"
  done
  for g in "${gloves[@]}"; do
    start "lookup_$g" hx_lookup_service --glove "$g" --config "$here/config/glove/lookup_paper_scale.yaml"
    start "glove_$g" hx_dexmo_gateway --glove "$g"
  done
  sleep "$warmup"
  declare -A before=()
  for i in "${!pids[@]}"; do before[$i]="$(cpu_ticks "${pids[$i]}")"; done
  sleep "$window"
  cpu_line=""
  scene_cpu=""
  for i in "${!pids[@]}"; do
    pct="$(awk -v a="${before[$i]}" -v b="$(cpu_ticks "${pids[$i]}")" -v t="$ticks" -v w="$window" \
           'BEGIN { printf "%.1f", 100 * (b - a) / t / w }')"
    [ "${names[$i]}" = scene ] && scene_cpu="$pct" || cpu_line+="${names[$i]} $pct, "
  done
  load="$(cut -d' ' -f1 /proc/loadavg)"
  for k in 1 2 3; do "$bin/hx" status --json --timeout 2.5 >"$out/$case-status-$k.json" 2>/dev/null || true; done
  stop_all
  [ "$case" = G1P1 ] && base_scene_cpu="$scene_cpu"
  ratio="-"
  [ -n "$base_scene_cpu" ] && ratio="$(awk -v a="$scene_cpu" -v b="$base_scene_cpu" 'BEGIN { printf "%.2f", a / b }')"
  python3 - "$out/$case" "$case" "$load" "$scene_cpu" "$ratio" "$cpu_line" "${gloves[*]:-}" "${platforms[*]:-}" <<'PY'
import json, statistics, sys
prefix, case, load, scene_cpu, ratio, cpu_line, gloves, platforms = sys.argv[1:9]
windows = []
for k in (1, 2, 3):
    try:
        windows.append({c["component"]: c["values"] for c in json.load(open(f"{prefix}-status-{k}.json"))})
    except (OSError, ValueError):
        pass
def figure(component, name):
    values = [w[component][name] for w in windows if component in w and name in w[component]]
    return statistics.median(values) if values else float("nan")
def pair(component, base):  # "-": no sample in the windows
    p50, p99 = figure(component, base + "_p50_us"), figure(component, base + "_p99_us")
    return "-" if not (p99 > 0) else f"{p50:.0f}/{p99:.0f}"
def instance(base, name, default):
    return base if name == default else f"{base}_{name}"
loops = []
for g in gloves.split():
    loops.append(f"glove {g} {pair(instance('lookup_service', g, 'right'), 'latency')}")
for p in platforms.split():
    gw = instance("cable_gateway", p, "a")
    loops.append(f"platform {p} {pair(gw, 'answer_latency')} ({figure(gw, 'stale_permille'):.0f})")
scene = "scene_service"
print(f"{case:<5} {load:<8} {scene_cpu + ' %':>9} {ratio:>7} {pair(scene, 'curve_query'):>22} {pair(scene, 'haptics'):>22}  "
      + "; ".join(loops))
print(f"{'':<5} CPU: {cpu_line.rstrip(', ')}")
PY
done
echo "# logs and statuses: $out"
