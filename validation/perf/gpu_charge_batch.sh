#!/usr/bin/env bash
# The charge on a CUDA host without deal.II, in stages that each fit one call of a few minutes
# (a later stage reuses the build of the first):
#   validation/perf/gpu_charge_batch.sh OUT build      configure and build the lean tree,
#                                                      unit and GPU tests, the GPU tests under
#                                                      compute-sanitizer (memcheck, racecheck)
#   validation/perf/gpu_charge_batch.sh OUT bench      charge_benchmark on the steady turning
#                                                      mill: N = 16 121 and 1e5 (outline wall),
#                                                      16 121 and 2e5 against the hex-surface wall
#                                                      without and with the coupler's copies
#   validation/perf/gpu_charge_batch.sh OUT profile    N = 1e6 and 1e5 measured, then Nsight
#                                                      Compute over 40 steps: each part's share of
#                                                      the time, DRAM bandwidth, occupancy
# JSON lines go to OUT/charge_benchmark.jsonl, the profiles' tables to OUT/profile_N.txt.
set -uo pipefail
# Tests side by side, each with all cores' OpenMP threads: spinning waiters starve the others
# (scripts/test.sh). Passive waiting took three GPU tests from over 240 s to 3 s each.
export OMP_WAIT_POLICY=passive
out="${1:?OUT}"
stage="${2:?build, bench or profile}"
mkdir -p "$out"
b=build-gpu
bench="$b/validation/perf/charge_benchmark"
case "$stage" in
build)
  {
    nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
    cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
      cmake --build "$b" -j "$(nproc)"
  } > "$out/build.log" 2>&1 || { tail -50 "$out/build.log"; exit 1; }
  # Two OpenMP threads per test: eight tests at once with a thread per core each spin-wait on one
  # another (the 106 tests took over 10 minutes that way, 5 s like this).
  (cd "$b" && OMP_NUM_THREADS=2 ctest -L "unit|gpu" -j 8 --output-on-failure) > "$out/tests.log" 2>&1
  echo "tests rc $?"; grep -E "tests passed|Failed|FAILED|Skipped" "$out/tests.log" | tail -8
  # Out-of-bounds and misaligned accesses (memcheck), shared-memory hazards (racecheck); each
  # ends with "ERROR SUMMARY: 0 errors" when clean.
  for tool in memcheck racecheck; do
    timeout 200 compute-sanitizer --tool "$tool" --error-exitcode 3 \
      "$b/tests/charge/test_charge" --gtest_filter='*Gpu*' > "$out/sanitizer_$tool.log" 2>&1
    echo "compute-sanitizer $tool rc $? ($(grep -E 'ERROR SUMMARY|tests? (PASSED|FAILED)' "$out/sanitizer_$tool.log" | tr '\n' ' '))"
  done
  ;;
bench)
  {
    for n in 16121 100000; do
      "$bench" --backend cuda --particles $n --steps 3000 --liner outline
    done
    for n in 16121 200000; do
      for e in 0 1; do
        "$bench" --backend cuda --particles $n --steps 3000 --liner hex-surface --exchange-every $e
      done
    done
  } >> "$out/charge_benchmark.jsonl" 2>> "$out/benchmark.log"
  echo "benchmark rc $?"
  cut -c1-600 "$out/charge_benchmark.jsonl"
  ;;
profile)
  # N = 1e6 measured, then 40 steps captured (the benchmark turns the profiler's capture on for
  # them alone), and the same at 1e5: the share of each part of a step, DRAM bandwidth and
  # occupancy of the steady mill. ncu intercepts every launch, so the rates of these lines go
  # to their own file (at 1e5 balls and more a step is milliseconds: the interception is small).
  metrics=gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum
  metrics+=,dram__throughput.avg.pct_of_peak_sustained_elapsed,sm__throughput.avg.pct_of_peak_sustained_elapsed
  metrics+=,sm__warps_active.avg.pct_of_peak_sustained_active,launch__registers_per_thread,launch__grid_size
  for n in 1000000 100000; do
    timeout 420 ncu --profile-from-start off --metrics "$metrics" --csv --print-units base --page raw \
      --log-file "$out/ncu_$n.csv" \
      "$bench" --backend cuda --particles $n --steps 2000 --liner outline --profile-steps 40 \
      >> "$out/charge_benchmark_under_ncu.jsonl" 2> "$out/ncu_$n.log"
    echo "ncu $n rc $?"
    python3 validation/perf/kernel_profile_table.py "$out/ncu_$n.csv" | tee "$out/profile_$n.txt"
  done
  cut -c1-600 "$out/charge_benchmark_under_ncu.jsonl"
  ;;
*)
  echo "stage must be build, bench or profile"; exit 2 ;;
esac
