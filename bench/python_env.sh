#!/usr/bin/env bash
# The platform loop with the C++ environment, then the Python wall (taking in
# the main thread, then in a callback): bench/platform_env.sh's cases
# "cpp python pycallback".
# Usage: bench/python_env.sh [BUILD_DIR] [SECONDS] [ROUNDS]
exec "$(dirname "${BASH_SOURCE[0]}")/platform_env.sh" "${1:-}" "${2:-30}" "${3:-1}" "cpp python pycallback"
