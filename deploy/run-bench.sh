#!/usr/bin/env bash
# The benchmark (README "Performance"): set up what is missing, build, then run cosim-bench,
# which prints the table and writes results/bench/bench.json and results/bench/bench.md.
# Usage: deploy/run-bench.sh [cosim-bench options]   e.g. --quick, --repeat 5, --domain-base 200
# With the default sizes it takes about 5 minutes on 2 cores (after the build); it uses the
# DDS domains 200-229 (--domain-base moves them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/setup.sh"
out=(--out "$root/results/bench/bench.json")
for arg in "$@"; do
  case "$arg" in --out|--out=*) out=() ;; esac
done
exec "$root/build/services/cosim-bench" "${out[@]}" "$@"
