#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) with clang and ASan/UBSan into build-fuzz/ and
# runs each for a while on a scratch copy of its seed corpus. Prints, per target, the
# executions and whether it crashed; exits 1 if any target crashed (the reproducer's path
# is printed). Installs the Debian packages that are missing (clang-14, libclang-rt-14-dev, ...).
# Usage: deploy/run-fuzz.sh [SECONDS_PER_TARGET]    (default 30)
# Environment passed to the fuzzers as is, e.g.
# COSIM_FUZZ_ALLOW_CDR_EXCEPTIONS=1, UBSAN_OPTIONS=suppressions=FILE (tests/fuzz/README.md).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-30}
case "$seconds" in
  -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
  ''|*[!0-9]*) echo "run-fuzz: SECONDS_PER_TARGET must be a whole number of seconds, got '$seconds'" >&2; exit 2 ;;
esac
[ "$seconds" -gt 0 ] || { echo "run-fuzz: SECONDS_PER_TARGET must be > 0" >&2; exit 2; }

packages=(
  clang-14 libclang-rt-14-dev cmake ninja-build
  libfastrtps-dev libfastcdr-dev fastddsgen libyaml-cpp-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "run-fuzz: installing missing packages: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cxx=clang++-14 cc=clang-14
command -v "$cxx" >/dev/null || { cxx=clang++; cc=clang; }

build_dir="$root/build-fuzz"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root/tests/fuzz" -B "$build_dir" -G Ninja \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" >/dev/null
cmake --build "$build_dir" -j "$jobs"

# Scratch space: working corpora (seeds + what the run finds), logs, crash files.
run_dir="$build_dir/runs/$(date +%Y%m%d-%H%M%S)-$$"
mkdir -p "$run_dir"
echo "run-fuzz: ${seconds} s per target; logs, corpora and crash files in $run_dir"

declare -A seeds=(
  [scenario_fuzzer]="$root/tests/fuzz/corpus/scenario"
  [sample_fuzzer]="$root/tests/fuzz/corpus/sample"
)

failed=0
summary=()
for target in scenario_fuzzer sample_fuzzer; do
  dir="$run_dir/$target"
  mkdir -p "$dir/corpus"
  cp "${seeds[$target]}"/* "$dir/corpus/"
  log="$dir/fuzz.log"
  args=(-max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$dir/")
  if [ "$target" = scenario_fuzzer ]; then
    args+=(-dict="$root/tests/fuzz/scenario.dict")
  fi
  set +e
  # libFuzzer stops itself after max_total_time; timeout only guards against a wedged run.
  ( cd "$dir" && timeout --kill-after=30 $((seconds + 300)) \
      "$build_dir/$target" "${args[@]}" "$dir/corpus" ) >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  corpus=$(find "$dir/corpus" -type f | wc -l)
  artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
  if [ "$rc" -eq 0 ]; then
    summary+=("$target: ${execs:-?} executions (${rate:-?}/s), corpus $corpus files, no crash")
  else
    failed=1
    echo
    echo "run-fuzz: $target FAILED (exit $rc); end of $log:"
    grep -v '^#[0-9]' "$log" | tail -n 40
    summary+=("$target: ${execs:-?} executions (${rate:-?}/s), CRASH (exit $rc): ${artifact:-no reproducer written, see $log}")
    [ -n "$artifact" ] && summary+=("  reproduce: $build_dir/$target $artifact")
  fi
done

echo
echo "run-fuzz: results"
printf '  %s\n' "${summary[@]}"
exit "$failed"
