#!/usr/bin/env bash
# The coupled exchange in device memory against the build before it, on a CUDA host without
# deal.II, in two calls of a few minutes each (the second reuses the first's builds):
#   validation/perf/gpu_exchange_batch.sh build OUT BASE_SOURCE
#     the lean CUDA build of this tree (build-gpu) and of BASE_SOURCE (its build-gpu), side by
#     side; then this tree's GPU tests and the exchange's tests;
#   validation/perf/gpu_exchange_batch.sh bench OUT BASE_SOURCE [REVOLUTIONS]
#     coupled_benchmark.sh with both programs in turn, twice (rigid, deformable, steel shell;
#     default 0.1 revolution at full speed), JSON lines to OUT/exchange_benchmark.jsonl with
#     "build": "base" or "this"; then compute-sanitizer memcheck on the exchange's GPU test.
# BASE_SOURCE is a source tree of the build to compare with (git archive REV | tar -x -C DIR).
set -uo pipefail
mode="${1:?build|bench}"
out="${2:?OUT}"
base="${3:?BASE_SOURCE}"
revolutions="${4:-0.1}"
mkdir -p "$out"
configure() { cmake -S "$1" -B "$1/build-gpu" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CUDA_ARCHITECTURES=90; }
case "$mode" in
  build)
    nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
    jobs=$(( $(nproc) / 2 ))
    { configure . && cmake --build build-gpu -j "$jobs"; } > "$out/build_this.log" 2>&1 &
    this_pid=$!
    { configure "$base" && cmake --build "$base/build-gpu" -j "$jobs" --target tumbler; } \
      > "$out/build_base.log" 2>&1 &
    base_pid=$!
    wait $this_pid; echo "build this rc $?"; wait $base_pid; echo "build base rc $?"
    grep -E "error|Error" "$out/build_this.log" "$out/build_base.log" | head -20
    (cd build-gpu && ctest -L gpu -j 4 --output-on-failure) > "$out/tests_gpu.log" 2>&1
    echo "gpu tests rc $?"; grep -E "tests passed|Failed|FAILED|Passed|Skipped" "$out/tests_gpu.log" | tail -20
    (cd build-gpu && OMP_NUM_THREADS=2 ctest -L unit -j 8 --output-on-failure) > "$out/tests_unit.log" 2>&1
    echo "unit tests rc $?"; grep -E "tests passed|Failed|FAILED" "$out/tests_unit.log" | tail -8
    ;;
  bench)
    for round in 1 2; do
      for build in base this; do
        program=build-gpu/tumbler
        [ "$build" = base ] && program="$base/build-gpu/tumbler"
        PYTHON=python3 validation/perf/coupled_benchmark.sh "$program" \
          "0.020:0.5:steel, 0.030:0.5:steel" "$revolutions" 2>> "$out/exchange_benchmark.log" |
          sed "s/^{/{\"build\": \"$build\", \"round\": $round, /" >> "$out/exchange_benchmark.jsonl"
        echo "benchmark $build round $round rc $?"
      done
    done
    python3 - "$out/exchange_benchmark.jsonl" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line)
    print(r["build"], r["round"], r["liner"], r["device"], "%.1f s/rev" % r["wall_seconds_per_revolution"],
          " ".join("%s %.2f" % (k, r[k]) for k in ("charge_share", "structure_share", "exchange_share",
                                                    "shell_share") if k in r))
PY
    timeout 100 compute-sanitizer --tool memcheck --error-exitcode 3 \
      build-gpu/tests/coupling/test_surface_link --gtest_filter='*Gpu*' \
      > "$out/exchange_memcheck.log" 2>&1
    echo "memcheck rc $? ($(grep -E 'ERROR SUMMARY|tests? (PASSED|FAILED)' "$out/exchange_memcheck.log" | tr '\n' ' '))"
    ;;
esac
