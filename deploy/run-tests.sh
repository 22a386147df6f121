#!/usr/bin/env bash
# The whole test suite: set up what is missing, build (tests included), run every test.
# Integration tests start real processes; each uses its own DDS domain, so they run in
# parallel safely.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/setup.sh"
jobs=$(nproc 2>/dev/null || echo 2)
exec ctest --test-dir "$root/build" --output-on-failure -j "$jobs" "$@"
