#!/usr/bin/env bash
# The main job: set up what is missing, build, and run the paper's three floors (flat, 3 deg
# upslope, 3 deg downslope) as distributed co-simulations, printing the results beside the
# paper's. Recordings and summaries go to results/paper/<scenario>/, and a report with the
# comparison tables and the paper's figures to results/paper/report.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${COSIM_RESULTS:-$root/results/paper}
"$root/deploy/setup.sh"
cosim="$root/build/services/cosim"
"$cosim" run "$root"/configs/paper/{flat,upslope,downslope}.yaml --out "$out" "$@"
"$cosim" report "$out"/paper-flat "$out"/paper-upslope "$out"/paper-downslope \
  --out "$out/report.md" >/dev/null
echo
echo "report: $out/report.md (figures in $out/figures/)"
