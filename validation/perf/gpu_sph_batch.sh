#!/usr/bin/env bash
# The slurry's SPH on a CUDA host without deal.II, in one call: the lean build's charge tests
# (the SPH's CPU-GPU parity among them) and compute-sanitizer's memcheck of the SPH's GPU test,
# sph_benchmark on the device at 1e5, 1e6 and 4e6 fluid particles and on the host's cores at
# 1e5, then Nsight Compute over 5 steps at 1e6: each pass's share of the GPU time.
#   validation/perf/gpu_sph_batch.sh OUT [quick]
# quick: the build, the GPU test and the benchmark alone (no sanitizer, no profile).
# JSON lines go to OUT/sph_benchmark.jsonl, the profile's table to OUT/sph_profile_1e6.txt.
set -uo pipefail
out="${1:?OUT}"
quick="${2:-}"
mkdir -p "$out"
b=build-gpu
bench="$b/validation/perf/sph_benchmark"
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)" --target test_charge sph_benchmark
} > "$out/build.log" 2>&1 || { tail -50 "$out/build.log"; exit 1; }
filter='Sph*'
[ "$quick" = quick ] && filter='SphGpu*'
OMP_NUM_THREADS=4 "$b/tests/charge/test_charge" --gtest_filter="$filter" > "$out/tests.log" 2>&1
echo "SPH tests rc $?"; grep -E "OK|FAILED|PASSED|SKIPPED" "$out/tests.log" | tail -20
[ "$quick" = quick ] || timeout 150 compute-sanitizer --tool memcheck --error-exitcode 3 \
  "$b/tests/charge/test_charge" --gtest_filter='SphGpu*' > "$out/sanitizer_memcheck.log" 2>&1
[ "$quick" = quick ] || echo "compute-sanitizer memcheck rc $? ($(grep -E 'ERROR SUMMARY' "$out/sanitizer_memcheck.log"))"
{
  "$bench" --backend cuda --particles 100000 --steps 400
  "$bench" --backend cuda --particles 1000000 --steps 200
  "$bench" --backend cuda --particles 4000000 --steps 60
  "$bench" --backend cpu --particles 100000 --steps 40
} >> "$out/sph_benchmark.jsonl" 2>> "$out/benchmark.log"
echo "benchmark rc $?"
cut -c1-520 "$out/sph_benchmark.jsonl"
[ "$quick" = quick ] && exit 0
metrics=gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum
metrics+=,dram__throughput.avg.pct_of_peak_sustained_elapsed,sm__throughput.avg.pct_of_peak_sustained_elapsed
metrics+=,sm__warps_active.avg.pct_of_peak_sustained_active,launch__registers_per_thread,launch__grid_size
timeout 200 ncu --profile-from-start off --metrics "$metrics" --csv --print-units base --page raw \
  --log-file "$out/ncu_1e6.csv" "$bench" --backend cuda --particles 1000000 --steps 20 \
  --profile-steps 5 >> "$out/sph_benchmark_under_ncu.jsonl" 2> "$out/ncu_1e6.log"
echo "ncu rc $?"
python3 validation/perf/kernel_profile_table.py "$out/ncu_1e6.csv" | tee "$out/sph_profile_1e6.txt"
