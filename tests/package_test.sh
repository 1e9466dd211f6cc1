#!/usr/bin/env bash
# The packages as a lab installs them (issue 25), between real processes:
#   1. deploy/package builds hx and hx-dev from the existing build dir;
#   2. in a private mount and network namespace (only loopback, a fresh
#      /dev/shm), over an overlay of / whose writes go to a tmpfs, chrooted,
#      with the source and build trees (wherever they are) and /work hidden
#      under empty tmpfs mounts:
#      a. the extracted hx (dpkg-deb -x), moved to another prefix, runs the
#         simulated lab (config/deploy/sim_lab.yaml, domain 153): both device
#         states arrive (hx echo of the moved tree);
#      b. apt installs the .debs (hx, hx-dev, python3-hx); no installed file names the source or build
#         tree; hx deploy systemd writes ExecStart=/usr/bin/hx launch
#         /etc/hx/LAB.yaml, which systemd-analyze verifies;
#      c. examples/client, built against the installed hx-dev only
#         (find_package(hx)), receives both device states of the lab that
#         /usr/bin/hx launch /etc/hx/sim_lab.yaml runs (domain 152), and so
#         does import hx of python3-hx;
#      d. examples/cable_driver, built against the installed hx-dev, drives
#         the installed hx_cable_gateway with the installed tension solver and
#         demo environment (domain 154): its commands are taken.
#   The machine is left as it was: every write lands in the overlay's tmpfs,
#   gone with the namespace.
#   tests/package_test.sh SOURCE_DIR BUILD_DIR          (root; ctest -R package_test)
# Prints the package sizes, the install time and the example's build time.
set -euo pipefail

if [ "${1:-}" = --in-chroot ]; then
  # --- 2., inside the chroot: /pkg holds the .debs and the examples --------
  source_dir="$2" build_dir="$3"
  fail() { echo "package_test: FAIL: $*" >&2; exit 1; }
  seconds_since() { awk -v start="$1" -v now="$(date +%s.%N)" 'BEGIN { printf "%.1f", now - start }'; }
  for tree in "$source_dir" "$build_dir"; do
    [ -z "$(ls -A "$tree" 2>/dev/null)" ] || fail "the tree $tree is visible"
  done
  [ ! -e /usr/bin/hx ] || fail "/usr/bin/hx exists before the install"

  echo "== a. the extracted package at another prefix (domain 153)"
  dpkg-deb -x /pkg/hx_*.deb /tmp/extracted
  mkdir -p /opt/elsewhere && mv /tmp/extracted/usr /opt/elsewhere/hx
  moved=/opt/elsewhere/hx
  "$moved/bin/hx" launch "$moved/share/hx/config/deploy/sim_lab.yaml" --domain 153 --duration 60 \
    > /tmp/moved_lab.log 2>&1 &
  moved_lab=$!
  for topic in hx/glove/right/state hx/cable/a/state; do
    "$moved/bin/hx" echo "$topic" --domain 153 -n 3 --timeout 40 > /tmp/moved_echo.log 2>&1 ||
      { cat /tmp/moved_echo.log /tmp/moved_lab.log; fail "no $topic from the moved tree's lab"; }
    echo "   $topic: 3 samples"
  done
  kill -TERM "$moved_lab"; wait "$moved_lab" || true

  echo "== b. apt installs hx, hx-dev and python3-hx"
  start=$(date +%s.%N)
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq /pkg/*.deb \
    > /tmp/apt.log 2>&1 || { cat /tmp/apt.log; fail "apt-get install"; }
  echo "   install time: $(seconds_since "$start") s"
  installed=$(dpkg -L $(ls /pkg/*.deb | sed "s@.*/@@; s@_.*@@") | while read -r f; do [ -f "$f" ] && echo "$f"; done)
  echo "   $(echo "$installed" | wc -l) files"
  leaks=$(echo "$installed" | xargs grep -l -a -F -e "$source_dir" -e "$build_dir" || true)
  [ -z "$leaks" ] || fail "installed files name the source or build tree: $leaks"
  [ -x /usr/bin/hx_cable_gateway ] && [ -x /usr/bin/hx_world ] && [ -f /usr/share/hx/config/dds/hx_profiles.xml ] &&
    [ -f /etc/hx/sim_lab.yaml ] && [ -f /usr/share/hx/web/index.html ] && [ -f /usr/share/man/man1/hx.1 ] &&
    [ -f /usr/lib/x86_64-linux-gnu/cmake/hx/hxConfig.cmake -o -f /usr/lib/cmake/hx/hxConfig.cmake ] ||
    fail "the FHS layout (bin, share/hx/config, /etc/hx, share/hx/web, man1, lib/cmake/hx)"
  hx deploy systemd /etc/hx/three_hosts.yaml --host devices -o /tmp/units > /dev/null 2>&1 || fail "hx deploy systemd"
  unit=$(ls /tmp/units/*.service)
  grep -q "^ExecStart=/usr/bin/hx launch /etc/hx/three_hosts.yaml --host devices" "$unit" || fail "ExecStart in $unit"
  verify=$(systemd-analyze verify "$unit" 2>&1 >/dev/null || true)
  [ -z "$verify" ] || fail "systemd-analyze verify $unit: $verify"
  echo "   $unit verifies"

  echo "== c. the examples against the installed hx-dev, the lab from /usr/bin/hx (domain 152)"
  for example in /pkg/examples/*/; do
    [ -f "$example/CMakeLists.txt" ] || continue
    name=$(basename "$example")
    start=$(date +%s.%N)
    { cmake -S "$example" -B "/tmp/examples/$name" -DCMAKE_BUILD_TYPE=Release &&
      cmake --build "/tmp/examples/$name" -j2; } > "/tmp/example_$name.log" 2>&1 ||
      { cat "/tmp/example_$name.log"; fail "examples/$name against the installed hx-dev"; }
    echo "   examples/$name built out of tree in $(seconds_since "$start") s"
  done
  hx launch /etc/hx/sim_lab.yaml --domain 152 --duration 90 > /tmp/lab.log 2>&1 &
  lab=$!
  hx echo hx/glove/right/state --domain 152 -n 1 --timeout 40 > /dev/null 2>&1 || { cat /tmp/lab.log; fail "lab up"; }
  hx echo hx/cable/a/state --domain 152 -n 1 --timeout 40 > /dev/null 2>&1 || { cat /tmp/lab.log; fail "lab up"; }
  /tmp/examples/client/hx_client_example --domain 152 --seconds 3 ||
    { cat /tmp/lab.log; fail "examples/client received no device state"; }
  if [ -n "$(ls /pkg/python3-hx_*.deb 2>/dev/null)" ]; then
    # python3-hx from /usr/lib/python3/dist-packages, its configuration from /usr/share/hx/config.
    HX_DOMAIN=152 /usr/bin/python3 -c '
import hx
s = hx.Lab().subscribe("hx/cable/a/state").take(timeout=20.0)
assert s is not None, "no hx/cable/a/state"
print("   import hx (%s): hx/cable/a/state seq %d, tension_n[0] %.1f N" % (hx.__file__, s.header.seq, s.tension_n[0]))
' || { cat /tmp/lab.log; fail "python3-hx: import hx and a state of the lab"; }
  fi
  kill -TERM "$lab"; wait "$lab" || true

  echo "== d. examples/cable_driver, built out of tree, drives the installed hx_cable_gateway (domain 154)"
  plugin=/tmp/examples/cable_driver/libexample_units.so
  [ -f "$plugin" ] || fail "examples/cable_driver built no $plugin"
  printf 'gateway:\n  platform: /usr/share/hx/config/cable/platform.yaml\n  driver:\n    plugin: %s\n    watchdog_ms: 20\n' \
    "$plugin" > /tmp/driver_gateway.yaml
  hx_demo_environment --config /usr/share/hx/config/cable/demo_env.yaml --domain 154 --log-level warn \
    > /tmp/driver_env.log 2>&1 &
  env_pid=$!
  hx_tension_solver --domain 154 --log-level warn > /tmp/driver_solver.log 2>&1 &
  solver_pid=$!
  sleep 1.5
  hx_cable_gateway --config /tmp/driver_gateway.yaml --domain 154 > /tmp/driver_gateway.log 2>&1 &
  gateway_pid=$!
  driver_logs() { for f in /tmp/driver_gateway.log /tmp/driver_solver.log /tmp/driver_env.log; do echo "--- $f"; cat "$f"; done; }
  accepted=0
  for _ in $(seq 30); do
    accepted=$(hx status --json --timeout 1.5 --domain 154 2>/dev/null | /usr/bin/python3 -c '
import json, sys
for c in json.load(sys.stdin):
    if c["component"] == "cable_gateway" and c["values"].get("driver_faults", 0) == 0:
        print(int(c["values"].get("commands_accepted", 0)))' || true)
    [ "${accepted:-0}" -gt 2000 ] && break
    sleep 1
  done
  [ "${accepted:-0}" -gt 2000 ] || { driver_logs; fail "the example driver's gateway took ${accepted:-no} commands (want > 2000)"; }
  grep -q "driver $plugin" /tmp/driver_gateway.log || { driver_logs; fail "the gateway did not name its plugin"; }
  echo "   the example driver's gateway took $accepted commands from the installed solver"
  kill -TERM "$gateway_pid" "$solver_pid" "$env_pid"
  for pid in "$gateway_pid" "$solver_pid" "$env_pid"; do wait "$pid" || fail "a node of the driver's loop exited with $?"; done
  echo "package_test: OK"
  exit 0
fi

if [ "${1:-}" = --in-namespace ]; then
  # --- 2., in the private namespaces: the overlay and the chroot -----------
  source_dir="$2" build_dir="$3" scratch="$4"
  ip link set lo up
  mount -t tmpfs tmpfs "$scratch/overlay"
  mkdir -p "$scratch/overlay/upper" "$scratch/overlay/work" "$scratch/overlay/root"
  root="$scratch/overlay/root"
  mount -t overlay overlay -o "lowerdir=/,upperdir=$scratch/overlay/upper,workdir=$scratch/overlay/work" "$root"
  mount --rbind /dev "$root/dev"
  mount -t tmpfs tmpfs "$root/dev/shm"  # Fast DDS's shared memory, this test's own
  mount -t proc proc "$root/proc"
  mount -t sysfs sysfs "$root/sys"
  mount -t tmpfs tmpfs "$root/tmp"
  mount -t tmpfs tmpfs "$root/run"
  # The source and build trees are not there, wherever the clone is (a CI
  # clone is not under /work); a build tree inside the source goes with it.
  for hidden in "$source_dir" "$build_dir" /work; do
    [ ! -d "$root$hidden" ] || mount -t tmpfs tmpfs "$root$hidden"
  done
  mkdir -p "$root/pkg"
  cp "$scratch"/*.deb "$scratch/package_test.sh" "$root/pkg/"
  cp -r "$source_dir/examples" "$root/pkg/examples"
  exec env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 \
    chroot "$root" /bin/bash /pkg/package_test.sh --in-chroot "$source_dir" "$build_dir"
fi

# --- 1. the packages, then 2. in a private mount and network namespace -------
source_dir="$(cd "$1" && pwd)" build_dir="$(cd "$2" && pwd)"
if [ "$(id -u)" -ne 0 ]; then echo "package_test: FAIL: run it as root (unshare, mount, chroot)" >&2; exit 1; fi
"$source_dir/deploy/package" "$build_dir" > "$build_dir/package_test_pack.log" 2>&1 ||
  { cat "$build_dir/package_test_pack.log"; exit 1; }
scratch=$(mktemp -d /tmp/hx-package-test.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
mkdir "$scratch/overlay"
cp "$build_dir"/packages/*.deb "$scratch/"
for deb in "$scratch"/*.deb; do
  echo "$(basename "$deb"): $(du -k "$deb" | cut -f1) KiB; Depends: $(dpkg-deb -f "$deb" Depends)"
done
cp "$0" "$scratch/package_test.sh"
unshare --mount --net --propagation private -- /bin/bash "$0" --in-namespace "$source_dir" "$build_dir" "$scratch"
