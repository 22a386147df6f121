#!/usr/bin/env bash
# The main job: set up what is missing, build, and run the paper's three floors (flat, 3 deg
# upslope, 3 deg downslope) as distributed co-simulations, printing the results beside the
# paper's. Recordings and summaries go to results/paper/<scenario>/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/setup.sh"
exec "$root/build/services/cosim" run "$root"/configs/paper/{flat,upslope,downslope}.yaml \
  --out "${COSIM_RESULTS:-$root/results/paper}" "$@"
