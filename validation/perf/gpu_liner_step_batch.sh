#!/usr/bin/env bash
# The explicit liner's step on a CUDA host without deal.II, in one call of under eight minutes:
#   validation/perf/gpu_liner_step_batch.sh OUT
# 1. the lean build (build-gpu) of tumbler, the liner's test and benchmark and charge_benchmark;
# 2. the liner's GPU tests (the CUDA backend against the CPU's, an inversion found late);
# 3. explicit_liner_benchmark on CUDA at 0.1 and 1.22 m, the verdict read every step and every 64
#    (the default); then the liner's CUDA file rebuilt with its registers capped at 128 and at 64
#    (TUMBLER_LINER_CUDA_REGISTERS), and back to none: JSON lines in OUT/liner_step.jsonl;
# 4. charge_benchmark at N = 16 121 (its smallest, the pilot slice) on the hex-surface wall,
#    then Nsight Compute's kernel times over 20 of its steps (what a small charge's step is);
# 5. the wet coupled run killed and resumed on the device (resume_wet_mill.prm), in the time left.
set -uo pipefail
# Tests side by side, each with all cores' OpenMP threads: spinning waiters starve the others.
export OMP_WAIT_POLICY=passive
out="${1:?OUT}"
mkdir -p "$out"
b=build-gpu
bench="$b/validation/perf/explicit_liner_benchmark"
registers() {
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 \
    -DTUMBLER_LINER_CUDA_REGISTERS="$1" >> "$out/build.log" 2>&1 &&
    cmake --build "$b" -j "$(nproc)" --target "${@:2}" >> "$out/build.log" 2>&1
}
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
registers 0 tumbler test_explicit_liner_backends explicit_liner_benchmark charge_benchmark ||
  { tail -40 "$out/build.log"; exit 1; }
echo "built after $SECONDS s"

"$b/tests/structure/test_explicit_liner_backends" > "$out/liner_tests.log" 2>&1
echo "liner tests rc $?"; grep -E "^\[  (PASSED|FAILED|SKIPPED) |Failure" "$out/liner_tests.log"

measure() {
  for length in 0.1 1.22; do
    for check in 1 64; do
      timeout 60 "$bench" --backend cuda --length $length --steps 2000 \
        --inversion-check-steps $check 2> /dev/null |
        sed "s/^{/{\"registers\": $1, /" >> "$out/liner_step.jsonl"
    done
  done
}
measure 0
for cap in 128 64; do
  registers $cap explicit_liner_benchmark && measure $cap
done
registers 0 explicit_liner_benchmark
python3 - "$out/liner_step.jsonl" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line)
    print("registers %3d L %.2f check %2d %-24s %7.1f us %.3e DoF-steps/s" % (
        r["registers"], r["length_m"], r["inversion_check_steps"], r["measure"],
        1e6 * r["seconds_per_step"], r["dof_steps_per_s"]))
PY
echo "liner benchmarks done after $SECONDS s"

charge="$b/validation/perf/charge_benchmark"
timeout 90 "$charge" --backend cuda --particles 16121 --steps 3000 --liner hex-surface \
  >> "$out/charge_small.jsonl" 2> "$out/charge_small.log"
echo "charge benchmark rc $?"; cut -c1-700 "$out/charge_small.jsonl"
timeout 120 ncu --profile-from-start off --metrics gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum,dram__throughput.avg.pct_of_peak_sustained_elapsed,sm__warps_active.avg.pct_of_peak_sustained_active,launch__registers_per_thread,launch__grid_size \
  --csv --print-units base --page raw --log-file "$out/ncu_charge_small.csv" \
  "$charge" --backend cuda --particles 16121 --steps 200 --liner hex-surface --profile-steps 20 \
  > /dev/null 2> "$out/ncu_charge_small.log"
echo "ncu rc $? after $SECONDS s"
python3 validation/perf/kernel_profile_table.py "$out/ncu_charge_small.csv" | tee "$out/charge_small_profile.txt"

left=$((470 - SECONDS))
if [ $left -gt 60 ]; then
  PYTHON=python3 timeout $left validation/tools/resume_check.sh "$b/tumbler" \
    validation/tools/resume_wet_mill.prm "$out/resume_wet" 0.2 > "$out/resume_wet.log" 2>&1
  echo "wet resume rc $? after $SECONDS s"; tail -12 "$out/resume_wet.log"
else
  echo "no time left for the wet resume ($left s)"
fi
