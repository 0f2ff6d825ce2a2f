#!/usr/bin/env bash
# The full-length pilot mill coupled on one GPU (issue figure: 10 revolutions in under 15 minutes),
# in one call: the lean CUDA build (build-gpu; incremental where it is built), then
# coupled_benchmark.sh with LENGTH=full (1.22 m, end walls, the liner mesh over the whole length:
# about 2e5 balls, 157 584 hexahedra) on the validation case's charge (10/20/30 mm by equal mass,
# Hertz-Mindlin at the default 1e8 Pa, Coupling/Added mass limit 0.16, so the time step is the
# charge's own 2.38e-5 s), the rigid and the deformable liner:
#   validation/perf/gpu_full_length_batch.sh OUT [REVOLUTIONS]   (default 0.05 at full speed)
# JSON lines to OUT/full_length.jsonl.
set -uo pipefail
export OMP_WAIT_POLICY=passive
out="${1:?OUT}"
revolutions="${2:-0.05}"
mkdir -p "$out"
b=build-gpu
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)" --target tumbler
} > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; exit 1; }
echo "built after $SECONDS s"
LENGTH=full RUNS="rigid deformable" PYTHON=python3 validation/perf/coupled_benchmark.sh \
  "$b/tumbler" "0.010:0.3333333333:steel, 0.020:0.3333333333:steel, 0.030:0.3333333334:steel" \
  "$revolutions" 0.16 > "$out/full_length.jsonl" 2> "$out/full_length.log"
echo "full-length benchmark rc $? after $SECONDS s"; tail -5 "$out/full_length.log"
python3 - "$out/full_length.jsonl" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line)
    s = r["wall_seconds_per_revolution"]
    shares = " ".join("%s %.2f" % (k, v) for k, v in r.items() if k.endswith("_share"))
    print("%-10s %d particles, step %.3e s: %.1f s a revolution, 10 revolutions %.1f min; "
          "whole run %.0f s; %s" % (r["liner"], r["particles"], r["time_step_s"], s, 10 * s / 60,
                                    r["wall_seconds"], shares))
PY
