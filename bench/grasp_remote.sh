#!/usr/bin/env bash
# The grasp of seed 001's demo between real processes with the stop rendered
# over the process loop (grasp_rendering: remote) at 2-40 kN/m, beside the
# default local rendering in the gateway's inner loop (10 kN/m + integral):
# the radius held against the simulated fingers' ~20 N squeeze (target 60 +- 1 mm).
# Usage: bench/grasp_remote.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
export HX_SOURCE_DIR="$here" HX_BINARY_DIR="$build" FASTRTPS_DEFAULT_PROFILES_FILE="$here/config/dds/hx_profiles.xml"
fastdds shm clean >/dev/null 2>&1 || true
"$build/bin/cable_scenario_test" --gtest_also_run_disabled_tests --gtest_filter='*GraspRemoteRenderingStiffnessSweep' |
  grep -E '^\[cable grasp sweep\]|FAILED|OK'
