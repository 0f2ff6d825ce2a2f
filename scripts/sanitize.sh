#!/usr/bin/env bash
# The unit and case tests under AddressSanitizer and UndefinedBehaviorSanitizer: configures and
# builds build-sanitize/ (TUMBLER_SANITIZE=ON, host code only, no CUDA, no benchmarks) and runs
# ctest -L "unit|case"; an invalid memory access or undefined behaviour stops the test that meets
# it. LeakSanitizer is off: OpenMPI's allocations at MPI_Init (its plugins' among them) are
# reported as leaks with one-frame stacks that no suppression can name. Extra arguments go to
# ctest (e.g. -E DefaultDeformable to leave out the 1-revolution coupled run).
#   scripts/sanitize.sh [ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
b=build-sanitize
# The sanitizers' options hold for the build too: it runs each test program to list its tests.
export ASAN_OPTIONS="detect_leaks=0:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1"
start=$SECONDS
cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUMBLER_SANITIZE=ON -DTUMBLER_CUDA=OFF \
  -DTUMBLER_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$b" -j "$(nproc)"
built=$SECONDS
rc=0
(cd "$b" && ctest -L "unit|case" -j "$(nproc)" --output-on-failure "$@") || rc=$?
echo "sanitizer build: $((built - start)) s to build, $((SECONDS - built)) s of tests, ctest rc $rc"
exit $rc
