#!/usr/bin/env bash
# The coupled run on a CUDA host without deal.II, in one call: the lean build's `tumbler`, its
# unit, case and GPU tests, then validation/perf/coupled_benchmark.sh with the charge and the
# liner on the device (Charge/Backend and Structure/Backend auto): the rigid slice, the
# deformable liner and the steel shell, wall seconds per revolution and each part's share.
#   validation/perf/gpu_coupled_batch.sh OUT [REVOLUTIONS]   (default 0.1 at full speed)
# JSON lines go to OUT/coupled_benchmark.jsonl.
set -uo pipefail
# Tests side by side, each with all cores' OpenMP threads: spinning waiters starve the others
# (scripts/test.sh). Passive waiting took three GPU tests from over 240 s to 3 s each.
export OMP_WAIT_POLICY=passive
out="${1:?OUT}"
revolutions="${2:-0.1}"
mkdir -p "$out"
b=build-gpu
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)"
} > "$out/build.log" 2>&1 || { tail -50 "$out/build.log"; exit 1; }
# Two OpenMP threads per test when eight run at once (docs/testing.md).
(cd "$b" && OMP_NUM_THREADS=2 ctest -L "unit|case|gpu" -j 8 --output-on-failure) > "$out/tests.log" 2>&1
echo "tests rc $?"; grep -E "tests passed|Failed|FAILED" "$out/tests.log" | tail -8
# python3 there holds h5py.
PYTHON=python3 validation/perf/coupled_benchmark.sh "$b/tumbler" "0.020:0.5:steel, 0.030:0.5:steel" \
  "$revolutions" > "$out/coupled_benchmark.jsonl" 2> "$out/coupled_benchmark.log"
echo "coupled benchmark rc $?"
cut -c1-700 "$out/coupled_benchmark.jsonl"
