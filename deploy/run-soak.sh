#!/usr/bin/env bash
# Soak test (issue 5): one million 1 ms lockstep steps, with every service's resident
# memory and the step rate sampled every 5 s. Not part of the default suite: it takes
# several minutes. Writes results/soak/soak.json (or $COSIM_SOAK_OUT).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/setup.sh"
export COSIM_SOAK=1
exec ctest --test-dir "$root/build" --output-on-failure --timeout 3600 -R '^Soak\.' "$@"
