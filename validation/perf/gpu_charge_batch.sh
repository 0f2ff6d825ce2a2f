#!/usr/bin/env bash
# One call on a CUDA host without deal.II: builds the charge-only configuration, runs
# the unit and GPU tests, the GPU tests again under compute-sanitizer (memcheck, racecheck), then the charge benchmark of the coupled run's wall (the liner mesh's
# contact surface) without and with the coupler's per-exchange copies, at the slice's and the
# full length's particle counts. JSON lines to OUT/charge_benchmark.jsonl, logs beside it.
#   validation/perf/gpu_charge_batch.sh [OUT]
set -uo pipefail
out="${1:-${OUT:-$PWD/gpu_out}}"
mkdir -p "$out"
b=build-gpu
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_CHARGE_ONLY=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)"
} > "$out/build.log" 2>&1 || { tail -50 "$out/build.log"; exit 1; }
(cd "$b" && ctest -L "unit|gpu" -j 8 --output-on-failure) > "$out/tests.log" 2>&1
echo "tests rc $?"; grep -E "tests passed|Failed|FAILED|Skipped" "$out/tests.log" | tail -8
# The device kernels under compute-sanitizer: out-of-bounds and misaligned accesses (memcheck),
# shared-memory hazards (racecheck). Each ends with "ERROR SUMMARY: 0 errors" when clean.
for tool in memcheck racecheck; do
  timeout 240 compute-sanitizer --tool "$tool" --error-exitcode 3 \
    "$b/tests/charge/test_charge" --gtest_filter='*Gpu*' > "$out/sanitizer_$tool.log" 2>&1
  echo "compute-sanitizer $tool rc $? ($(grep -E 'ERROR SUMMARY|tests? (PASSED|FAILED)' "$out/sanitizer_$tool.log" | tr '\n' ' '))"
done
bench="$b/validation/perf/charge_benchmark"
for n in 16121 200000; do
  "$bench" --backend cuda --particles $n --settle 12000 --steps 3000 --liner outline
  "$bench" --backend cuda --particles $n --settle 12000 --steps 3000 --liner hex-surface
  for e in 1 4; do
    "$bench" --backend cuda --particles $n --settle 12000 --steps 3000 --liner hex-surface --exchange-every $e
  done
done > "$out/charge_benchmark.jsonl" 2> "$out/benchmark.log"
echo "benchmark rc $?"
# Where the exchange's time goes: a profile of the every-step exchange at full length (kernels
# and copies), where nsys exists.
if command -v nsys > /dev/null; then
  nsys profile -o "$out/exchange1" --force-overwrite true --stats=false \
    "$bench" --backend cuda --particles 200000 --settle 2000 --steps 1000 --liner hex-surface --exchange-every 1 \
    > /dev/null 2>&1
  nsys stats --report cuda_gpu_kern_sum,cuda_gpu_mem_time_sum,cuda_api_sum --format csv "$out/exchange1.nsys-rep" \
    > "$out/exchange1_profile.csv" 2>&1
  rm -f "$out/exchange1.nsys-rep" "$out/exchange1.sqlite"
  head -c 6000 "$out/exchange1_profile.csv"
fi
cut -c1-260 "$out/charge_benchmark.jsonl"
