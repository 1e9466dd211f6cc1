#!/usr/bin/env bash
# Builds bench/loan/loan_pingpong (the anchor pair with a zero-copy loan mode)
# into DIR (default: a temp dir). Benchmark only: not part of the CMake build.
#   bench/loan/build.sh DIR && DIR/loan_pingpong pong loan 14 & DIR/loan_pingpong ping loan 10
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$(mktemp -d)}
mkdir -p "$out" && cp "$here/Ping.idl" "$out/" && cd "$out"
fastddsgen -replace Ping.idl >/dev/null
g++ -O2 -std=c++17 -o loan_pingpong "$here/loan_pingpong.cpp" Ping.cxx PingPubSubTypes.cxx -I. -lfastrtps -lfastcdr -lpthread
echo "$out/loan_pingpong"
