#!/usr/bin/env bash
# The explicit liner on a CUDA host without deal.II, in one call of a few minutes:
#   validation/perf/gpu_liner_batch.sh OUT
# 1. configures the lean tree (build-gpu, shared with gpu_charge_batch.sh) and builds the liner's
#    test and benchmark;
# 2. runs the liner's tests (the CUDA backend against the CPU one);
# 3. explicit_liner_benchmark on the CPU (all cores) and CUDA, for the pilot slice (0.1 m) and the
#    full-length pilot mill (1.22 m), JSON lines to OUT/explicit_liner_benchmark.jsonl;
# 4. Nsight Compute over 20 full-length steps: each part's share of the step, DRAM bandwidth,
#    occupancy (OUT/liner_profile.txt);
# 5. one step's kernels in Nsight Compute's sections (stalls, local memory, occupancy);
# 6. compute-sanitizer memcheck on the GPU test (last: the slowest and least likely to fail).
set -uo pipefail
out="${1:?OUT}"
mkdir -p "$out"
b=build-gpu
bench="$b/validation/perf/explicit_liner_benchmark"
test="$b/tests/structure/test_explicit_liner_backends"
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)" --target test_explicit_liner_backends explicit_liner_benchmark
} > "$out/liner_build.log" 2>&1 || { tail -50 "$out/liner_build.log"; exit 1; }

"$test" > "$out/liner_tests.log" 2>&1
echo "liner tests rc $?"; grep -E "^\[  (PASSED|FAILED|SKIPPED) |Failure|relative" "$out/liner_tests.log" | head -20

for length in 0.1 1.22; do
  for backend in cpu cuda; do
    steps=200
    [ "$backend" = cpu ] && [ "$length" = 1.22 ] && steps=40
    timeout 200 "$bench" --backend $backend --length $length --steps $steps \
      >> "$out/explicit_liner_benchmark.jsonl" 2>> "$out/liner_benchmark.log"
    echo "benchmark $backend $length rc $?"
  done
done
cut -c1-400 "$out/explicit_liner_benchmark.jsonl"

metrics=gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum
metrics+=,dram__throughput.avg.pct_of_peak_sustained_elapsed,sm__throughput.avg.pct_of_peak_sustained_elapsed
metrics+=,sm__warps_active.avg.pct_of_peak_sustained_active,launch__registers_per_thread,launch__grid_size
timeout 300 ncu --profile-from-start off --metrics "$metrics" --csv --print-units base --page raw \
  --log-file "$out/ncu_liner.csv" \
  "$bench" --backend cuda --length 1.22 --steps 20 --profile-steps 20 \
  >> "$out/explicit_liner_benchmark_under_ncu.jsonl" 2> "$out/ncu_liner.log"
echo "ncu rc $?"
python3 validation/perf/kernel_profile_table.py "$out/ncu_liner.csv" | tee "$out/liner_profile.txt"

# One step's kernels in Nsight Compute's sections: where the cell force's warps stall, its local
# memory (spilled registers) and its occupancy limit.
timeout 200 ncu --profile-from-start off --section LaunchStats --section Occupancy \
  --section WarpStateStats --section MemoryWorkloadAnalysis --section ComputeWorkloadAnalysis \
  "$bench" --backend cuda --length 1.22 --steps 5 --profile-steps 1 \
  > "$out/ncu_liner_sections.txt" 2> "$out/ncu_liner_sections.log"
echo "ncu sections rc $?"
grep -E "^  [a-zA-Z_].*\(|Registers Per|Local|Stall|Achieved Occupancy|Theoretical Occupancy|Block Limit|Duration|Memory Throughput|DRAM Throughput|Warp Cycles Per Issued" \
  "$out/ncu_liner_sections.txt" | cut -c1-160 | head -120

timeout 200 compute-sanitizer --tool memcheck --error-exitcode 3 "$test" --gtest_filter='*Gpu*' \
  > "$out/liner_sanitizer_memcheck.log" 2>&1
echo "compute-sanitizer memcheck rc $? ($(grep -E 'ERROR SUMMARY|tests? (PASSED|FAILED)' "$out/liner_sanitizer_memcheck.log" | tr '\n' ' '))"
