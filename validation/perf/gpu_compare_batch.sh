#!/usr/bin/env bash
# This tree's lean CUDA build against another's, on a CUDA host without deal.II, in two calls of
# under ten minutes each (the second reuses the first's builds while the machine is held):
#   validation/perf/gpu_compare_batch.sh build OUT BASE_SOURCE
#     the lean CUDA builds of this tree (build-gpu, every target) and of BASE_SOURCE (its
#     build-gpu: tumbler and explicit_liner_benchmark) side by side; then this tree's GPU tests
#     (ctest -L gpu; gpu_liner_step_batch.sh adds a wet run killed and resumed);
#   validation/perf/gpu_compare_batch.sh bench OUT BASE_SOURCE [REVOLUTIONS]
#     explicit_liner_benchmark of both builds on CUDA (the pilot slice, 0.1 m, and the full
#     length, 1.22 m), then coupled_benchmark.sh with both programs in turn, twice (rigid,
#     deformable, steel shell; default 0.05 revolutions at full speed), JSON lines with "build":
#     "base" or "this" in OUT/liner_benchmark.jsonl and OUT/coupled_benchmark.jsonl; last
#     compute-sanitizer memcheck on the liner's and the exchange's GPU tests.
# BASE_SOURCE is a source tree of the build to compare with (git archive REV | tar -x -C DIR).
# On a lent machine carry it into the build call only: carried again, it replaces its build.
set -uo pipefail
# Tests side by side, each with all cores' OpenMP threads: spinning waiters starve the others
# (scripts/test.sh). Passive waiting took three GPU tests from over 240 s to 3 s each.
export OMP_WAIT_POLICY=passive
mode="${1:?build|bench}"
out="${2:?OUT}"
base="${3:?BASE_SOURCE}"
revolutions="${4:-0.05}"
mkdir -p "$out"
start=$SECONDS
configure() { cmake -S "$1" -B "$1/build-gpu" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CUDA_ARCHITECTURES=90; }
program() { if [ "$1" = base ]; then echo "$base/build-gpu/$2"; else echo "build-gpu/$2"; fi; }
case "$mode" in
  build)
    nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
    jobs=$(( $(nproc) / 2 ))
    { configure . && cmake --build build-gpu -j "$jobs"; } > "$out/build_this.log" 2>&1 &
    this_pid=$!
    { configure "$base" &&
        cmake --build "$base/build-gpu" -j "$jobs" --target tumbler explicit_liner_benchmark; } \
      > "$out/build_base.log" 2>&1 &
    base_pid=$!
    wait $this_pid; echo "build this rc $?"; wait $base_pid; echo "build base rc $?"
    echo "built after $((SECONDS - start)) s"
    grep -E "error|Error" "$out/build_this.log" "$out/build_base.log" | head -20
    (cd build-gpu && ctest -L gpu -j 4 --output-on-failure --timeout 240) > "$out/tests_gpu.log" 2>&1
    echo "gpu tests rc $? after $((SECONDS - start)) s"
    grep -E "tests passed|Failed|FAILED|\*\*\*|Passed|Skipped" "$out/tests_gpu.log" | tail -30
    ;;
  bench)
    for build in base this; do
      for length in 0.1 1.22; do
        timeout 120 "$(program $build validation/perf/explicit_liner_benchmark)" --backend cuda \
          --length $length --steps 2000 2>> "$out/liner_benchmark.log" |
          sed "s/^{/{\"build\": \"$build\", /" >> "$out/liner_benchmark.jsonl"
        echo "liner benchmark $build $length rc $?"
      done
    done
    cut -c1-500 "$out/liner_benchmark.jsonl"
    for round in 1 2; do
      for build in base this; do
        PYTHON=python3 validation/perf/coupled_benchmark.sh "$(program $build tumbler)" \
          "0.020:0.5:steel, 0.030:0.5:steel" "$revolutions" 2>> "$out/coupled_benchmark.log" |
          sed "s/^{/{\"build\": \"$build\", \"round\": $round, /" >> "$out/coupled_benchmark.jsonl"
        echo "coupled benchmark $build round $round rc $? after $((SECONDS - start)) s"
      done
    done
    python3 - "$out/coupled_benchmark.jsonl" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line)
    print(r["build"], r["round"], r["liner"], r["device"], "%.1f s/rev" % r["wall_seconds_per_revolution"],
          " ".join("%s %.2f" % (k, r[k]) for k in ("charge_share", "structure_share", "exchange_share",
                                                    "shell_share") if k in r))
PY
    for t in tests/structure/test_explicit_liner_backends tests/coupling/test_surface_link; do
      timeout 100 compute-sanitizer --tool memcheck --error-exitcode 3 "build-gpu/$t" \
        --gtest_filter='*Gpu*' > "$out/memcheck_$(basename $t).log" 2>&1
      echo "memcheck $(basename $t) rc $? ($(grep -E 'ERROR SUMMARY|tests? (PASSED|FAILED)' "$out/memcheck_$(basename $t).log" | tr '\n' ' '))"
    done
    ;;
esac
