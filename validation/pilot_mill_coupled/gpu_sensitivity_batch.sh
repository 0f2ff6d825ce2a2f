#!/usr/bin/env bash
# The sensitivity study's runs on one GPU, in one call: the lean CUDA build (build-gpu,
# incremental), then sensitivity.sh with JOBS runs sharing the device, then each complete run's
# result file without its wear maps (the rest is what the table and `tumbler compare` read) in
# OUT/results.tar.gz, split into 15 MB parts where larger:
#   validation/pilot_mill_coupled/gpu_sensitivity_batch.sh OUT JOBS REVOLUTIONS [NAME ...]
set -uo pipefail
export OMP_WAIT_POLICY=passive
out="${1:?OUT}"
jobs="${2:?JOBS}"
revolutions="${3:?REVOLUTIONS}"
shift 3
here="$(cd "$(dirname "$0")" && pwd)"
b=build-gpu
mkdir -p "$out"
{
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  cmake -S . -B "$b" -DTUMBLER_LEAN=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 &&
    cmake --build "$b" -j "$(nproc)" --target tumbler
} > "$out/build.log" 2>&1 || { tail -40 "$out/build.log"; exit 1; }
echo "built after $SECONDS s"
work="$PWD/sensitivity_work"
PYTHON=python3 "$here/sensitivity.sh" "$b" "$work" "$jobs" "$revolutions" "$@" 2>&1 | tee "$out/study.txt"
echo "study done after $SECONDS s"
mkdir -p "$work/strip"
for d in "$work"/*/; do
  name="$(basename "$d")"
  [[ -f "$d/out/result.h5" ]] && grep -q "^complete" "$d/status" 2>/dev/null || continue
  python3 - "$d/out/result.h5" "$work/strip/$name.h5" <<'PY'
import sys, h5py
src, dst = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "w")
for k, v in src.attrs.items():
    dst.attrs[k] = v
for k in src:
    if k != "wear":
        src.copy(k, dst)
PY
  cp "$d/case.prm" "$work/strip/$name.prm"; tail -5 "$d/log" > "$work/strip/$name.log"
done
tar czf "$out/results.tar.gz" -C "$work/strip" .
size=$(stat -c %s "$out/results.tar.gz")
if [[ $size -gt 15000000 ]]; then
  split -b 15000000 -d "$out/results.tar.gz" "$out/results.tar.gz.part"
  rm "$out/results.tar.gz"
fi
ls -la "$out"
