#!/usr/bin/env bash
# The step-rate cost of DDS-Security: runs SCENARIO plain and secured, alternately, RUNS
# times each, and prints each wall time (summary.json) and the median secured/plain ratio.
# Usage: deploy/security/measure-cost.sh [SCENARIO] [RUNS] [FIRST_DOMAIN]
#   defaults: configs/examples/flat_1ms.yaml (10 001 steps of 1 ms), 5 runs, domain 200
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
scenario=${1:-$root/configs/examples/flat_1ms.yaml}
runs=${2:-5}
domain=${3:-200}
cosim=${COSIM:-$root/build/services/cosim}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$root/deploy/security/make-pki.sh" "$work/pki" >/dev/null
wall() { sed -n 's/.*"wall_time_s": \([0-9.e+-]*\).*/\1/p' "$1/summary.json"; }
plain=()
secure=()
for i in $(seq 1 "$runs"); do
  "$cosim" run "$scenario" --out "$work/plain-$i" --domain "$domain" >/dev/null
  "$cosim" run "$scenario" --out "$work/secure-$i" --domain "$((domain + 1))" \
    --secure "$work/pki" >/dev/null
  plain+=("$(wall "$work/plain-$i")")
  secure+=("$(wall "$work/secure-$i")")
  echo "run $i: plain ${plain[-1]} s, secured ${secure[-1]} s"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
p=$(median "${plain[@]}")
s=$(median "${secure[@]}")
echo "median wall time: plain $p s, secured $s s, ratio $(awk -v s="$s" -v p="$p" 'BEGIN {printf "%.3f", s/p}')"
