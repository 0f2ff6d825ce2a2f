#!/usr/bin/env bash
# Where a coupled run's step goes on one GPU, in one call: the lean CUDA build (build-gpu, every
# target, incremental) and its GPU tests, then coupled_benchmark.sh's deformable run under Nsight
# Compute with capture off until the run reaches full speed (`tumbler run` starts the capture
# there: the turning mill, not the settling charge), which times COUNT kernels after skipping
# SKIP more launches (by default 400 kernels, about 20 steps, after 2000), and the rigid and
# deformable runs without the profiler for the wall time per step:
#   validation/perf/gpu_coupled_profile_batch.sh OUT [LENGTH] [SKIP] [COUNT]
# LENGTH is slice (default) or full (coupled_benchmark.sh). The table (kernel_profile_table.py
# --kernels) goes to OUT/profile.txt; its GPU time per step against the wall time per step tells
# what the host adds (launches, waits).
set -uo pipefail
export OMP_WAIT_POLICY=passive
out="${1:?OUT}"
length="${2:-slice}"
skip="${3:-2000}"
count="${4:-400}"
mkdir -p "$out"
b=build-gpu
classes="0.020:0.5:steel, 0.030:0.5:steel" limit=0.05
if [ "$length" = full ]; then
  classes="0.010:0.3333333333:steel, 0.020:0.3333333333:steel, 0.030:0.3333333334:steel"
  limit=0.16
fi
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)"
} > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; exit 1; }
echo "built after $SECONDS s"
(cd "$b" && ctest -L gpu -j 4 --output-on-failure --timeout 240) > "$out/tests_gpu.log" 2>&1
echo "gpu tests rc $? after $SECONDS s"; grep -E "tests passed|\*\*\*Failed|Failure" "$out/tests_gpu.log" | head
metrics=gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum
metrics+=,dram__throughput.avg.pct_of_peak_sustained_elapsed
metrics+=,sm__warps_active.avg.pct_of_peak_sustained_active,launch__registers_per_thread
LAUNCHER="ncu --profile-from-start off --launch-skip $skip --launch-count $count --metrics $metrics --csv --print-units base \
--page raw --log-file $out/ncu_coupled.csv" LENGTH=$length RUNS=deformable PYTHON=python3 \
  validation/perf/coupled_benchmark.sh "$b/tumbler" "$classes" 0.01 $limit \
  > "$out/under_ncu.jsonl" 2> "$out/under_ncu.log"
echo "run under ncu rc $? after $SECONDS s"
python3 validation/perf/kernel_profile_table.py "$out/ncu_coupled.csv" --kernels | tee "$out/profile.txt"
LENGTH=$length RUNS="rigid deformable" PYTHON=python3 \
  validation/perf/coupled_benchmark.sh "$b/tumbler" "$classes" 0.05 $limit \
  > "$out/coupled.jsonl" 2> "$out/coupled.log"
echo "runs rc $? after $SECONDS s"
python3 - "$out/coupled.jsonl" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line)
    print("%-10s %.1f s a revolution at a step of %.4e s; list builds %s, wall bin builds %s "
          "(%.2f s)" % (r["liner"], r["wall_seconds_per_revolution"], r["time_step_s"],
                        r.get("list_builds"), r.get("wall_bin_builds"),
                        r.get("wall_bin_build_seconds", 0)))
PY
