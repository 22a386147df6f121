#!/usr/bin/env bash
# Builds the tests that need AddressSanitizer (a ParticipantHost destroyed while samples
# arrive: tests/teardown/) into build-asan/ with -DCOSIM_ASAN=ON, and runs them. Any use of
# freed memory aborts the test. Needs what deploy/setup.sh installs.
# Usage: deploy/run-asan.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCOSIM_ASAN=ON >/dev/null
cmake --build "$root/build-asan" -j "$jobs" --target cosim_host_teardown_tests
# detect_leaks=0: Fast DDS keeps process-wide singletons until exit.
# new_delete_type_mismatch=0: Debian's Fast DDS 2.9 itself deletes an RTPSReader member
# through a type of another size (~RTPSReader, reported on every reader deleted); it is
# not built with ASan, so this is the only report of its own that reaches us.
ASAN_OPTIONS=detect_leaks=0:new_delete_type_mismatch=0:abort_on_error=1 \
  "$root/build-asan/tests/cosim_host_teardown_tests"
