#!/usr/bin/env bash
# Every GPU test of the lean tree, a wet coupled run killed and resumed on the device, and a
# profile of the explicit liner's step at the pilot slice's size, on a CUDA host without deal.II
# in one call of under ten minutes:
#   validation/perf/gpu_tests_batch.sh OUT
# 1. configures and builds the lean tree (build-gpu);
# 2. ctest -L gpu (each backend against the CPU's);
# 3. validation/tools/resume_check.sh on resume_wet_mill.prm (the pulp on the deformable rubber);
# 4. explicit_liner_benchmark on CUDA at 0.1 m, and Nsight Compute's launch, occupancy and warp
#    state sections for the step's kernels (OUT/liner_slice_sections.txt).
set -uo pipefail
# Tests side by side, each with all cores' OpenMP threads: spinning waiters starve the others
# (scripts/test.sh). Passive waiting took three GPU tests from over 240 s to 3 s each.
export OMP_WAIT_POLICY=passive
out="${1:?OUT}"
mkdir -p "$out"
b=build-gpu
start=$SECONDS
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)"
} > "$out/build.log" 2>&1 || { tail -50 "$out/build.log"; exit 1; }
echo "build $((SECONDS - start)) s"

(cd "$b" && ctest -L gpu -j 4 --output-on-failure --timeout 240) > "$out/tests_gpu.log" 2>&1
echo "gpu tests rc $? after $((SECONDS - start)) s"
grep -E "tests passed|Failed|FAILED|\*\*\*" "$out/tests_gpu.log" | tail -20

PYTHON=python3 timeout 300 validation/tools/resume_check.sh "$b/tumbler" \
  validation/tools/resume_wet_mill.prm "$out/resume_wet" 0.2 > "$out/resume_wet.log" 2>&1
echo "wet resume rc $? after $((SECONDS - start)) s"; tail -15 "$out/resume_wet.log"
grep -h -E "revolution|pulp|slurry" "$out/resume_wet/killed.log" 2>/dev/null | head -5

bench="$b/validation/perf/explicit_liner_benchmark"
timeout 60 "$bench" --backend cuda --length 0.1 --steps 3000 >> "$out/explicit_liner_benchmark.jsonl"
echo "liner benchmark rc $?"; cut -c1-600 "$out/explicit_liner_benchmark.jsonl"
timeout 120 ncu --profile-from-start off --section LaunchStats --section Occupancy \
  --section WarpStateStats --section SpeedOfLight --section MemoryWorkloadAnalysis \
  "$bench" --backend cuda --length 0.1 --steps 10 --profile-steps 1 \
  > "$out/liner_slice_sections.txt" 2> "$out/liner_slice_ncu.log"
echo "ncu rc $? after $((SECONDS - start)) s"
grep -E "^  [A-Za-z_].*\(|Registers Per|Achieved Occupancy|Theoretical Occupancy|Duration|Block Limit Reg|Local|Stall|Warp Cycles Per Issued" \
  "$out/liner_slice_sections.txt" | head -80
