#!/usr/bin/env bash
# A run killed after a checkpoint and resumed, against the same run uninterrupted:
#   validation/tools/resume_check.sh TUMBLER CASE.prm OUT KILL_AFTER_S
# Runs CASE (which sets Output/Checkpoint interval) twice, into OUT/uninterrupted and
# OUT/killed (Output/Directory is replaced), kills the second with SIGKILL once its checkpoint
# has reached KILL_AFTER_S of simulated time, resumes it with `tumbler resume`, and prints for
# every numeric dataset of result.h5 that differs its largest difference relative to its largest
# value (on the CPU only the atomic sums, spectra and wear, differ; on a GPU two runs of a case
# differ as the charge is chaotic).
# RESUMER: the tumbler that resumes (default TUMBLER): a full build's checkpoint resumed by a
#   lean build, or the other way round.
# PYTHON: an interpreter with h5py (default /usr/bin/python3).
set -euo pipefail
tumbler="${1:?TUMBLER}"
case_file="${2:?CASE.prm}"
out="${3:?OUT}"
kill_after="${4:?KILL_AFTER_S}"
resumer="${RESUMER:-$tumbler}"
python="${PYTHON:-/usr/bin/python3}"
mkdir -p "$out"
for run in uninterrupted killed; do
  sed "s|^\( *set Directory *=\).*|\1 $out/$run|" "$case_file" > "$out/$run.prm"
done
"$tumbler" run "$out/uninterrupted.prm" --quiet > "$out/uninterrupted.log" 2>&1
"$tumbler" run "$out/killed.prm" --quiet > "$out/killed.log" 2>&1 &
pid=$!
checkpoint_time() {
  "$python" -c "
import sys, h5py
try:
    print(h5py.File(sys.argv[1], 'r')['/charge/time'][0])
except Exception:
    print(0)" "$out/killed/checkpoint.h5"
}
until "$python" -c "import sys; sys.exit(0 if float('$(checkpoint_time)') >= $kill_after else 1)"; do
  kill -0 $pid 2> /dev/null || { echo "the run ended before it was killed"; exit 1; }
  sleep 0.2
done
kill -9 $pid
wait $pid 2> /dev/null || true
echo "killed at its checkpoint of t = $(checkpoint_time) s"
"$resumer" resume "$out/killed/checkpoint.h5" --quiet > "$out/resumed.log" 2>&1
"$python" - "$out/uninterrupted/result.h5" "$out/killed/result.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
same, differing = 0, []
def visit(name, obj):
    global same
    if not isinstance(obj, h5py.Dataset) or name.startswith("performance"):
        return
    x = np.asarray(obj[()])
    if x.dtype.kind not in "fiu":
        return
    if name not in b:
        differing.append((name, float("inf")))
        return
    y = np.asarray(b[name][()])
    if x.shape != y.shape:
        differing.append((name, float("inf")))
    elif np.array_equal(x, y, equal_nan=True):
        same += 1
    else:
        scale = np.nanmax(np.abs(x.astype(float))) or 1.0
        differing.append((name, float(np.nanmax(np.abs(x.astype(float) - y.astype(float))) / scale)))
a.visititems(visit)
print("datasets the same bit for bit: %d; differing: %d" % (same, len(differing)))
for name, d in sorted(differing, key=lambda t: -t[1])[:15]:
    print("  %-60s %.3g of its largest" % (name, d))
PY
