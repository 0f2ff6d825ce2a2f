#!/usr/bin/env bash
# Wall time per revolution of the coupled pilot-mill slice against the rigid run on the same
# backend, split into charge, structure and exchange, and with the steel shell (Shell/Model =
# ring) with the shell's share: one JSON line per run on stdout.
#   validation/perf/coupled_benchmark.sh [TUMBLER] [CLASSES] [REVOLUTIONS] [ADDED_MASS_LIMIT]
# TUMBLER: the program (default build/tumbler); CLASSES: Charge/Size classes (default the
# embedded default's 20/30 mm; the validation's graded 10/20/30 mm is
# "0.010:0.3333333333:steel, 0.020:0.3333333333:steel, 0.030:0.3333333334:steel");
# REVOLUTIONS: measured at full speed (default 0.05; the figure is scaled to one revolution);
# ADDED_MASS_LIMIT: Coupling/Added mass limit (default the parameter's default, 0.05; the
# validation case's is 0.16).
# PYTHON: an interpreter with h5py (default /usr/bin/python3).
# RUNS: which runs, of "rigid deformable shell" (the default, in that order).
# LENGTH: slice (default: the 0.1 m periodic slice) or full (Mill/Full length with end walls,
# the liner mesh over the whole length).
# LAUNCHER: a command that runs tumbler (a profiler: gpu_coupled_profile_batch.sh), default none.
# The runs settle (0.3 s) and spin up (0.2 s) first; the figure per revolution is the wall time
# at full speed over the revolutions turned there, and the charge/structure/exchange shares are
# those of the whole run. A benchmark, never a timed test.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
tumbler="${1:-$here/../../build/tumbler}"
classes="${2:-0.020:0.5:steel, 0.030:0.5:steel}"
revolutions="${3:-0.05}"
added_mass_limit="${4:-0.05}"
python="${PYTHON:-/usr/bin/python3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
runs="${RUNS:-rigid deformable shell}"
length="${LENGTH:-slice}"
case "$length" in
  slice) mill_length="" ;;
  full) mill_length="set Length = 1.22
  set Full length = 1.22
  set Axial boundary = end walls" ;;
  *) echo "LENGTH must be slice or full, got '$length'" >&2; exit 2 ;;
esac
for run in $runs; do
  case "$run" in rigid|deformable|shell) ;;
    *) echo "RUNS takes rigid, deformable and shell, got '$run'" >&2; exit 2 ;;
  esac
  liner=deformable shell=rigid
  [ "$run" = rigid ] && liner=rigid
  [ "$run" = shell ] && shell=ring
  cat > "$work/$run.prm" <<PRM
subsection Mill
  set Settling time = 0.3
  set Spin-up time = 0.2
  set Revolutions = $revolutions
  $mill_length
end
subsection Liner mesh
  set Length = $length
end
subsection Charge
  set Size classes = $classes
end
subsection Coupling
  set Liner = $liner
  set Added mass limit = $added_mass_limit
end
subsection Shell
  set Model = $shell
end
subsection Output
  set Directory = $work/$run
  set Frame interval = 0
  set Plots = false
end
PRM
  ${LAUNCHER:-} "$tumbler" run "$work/$run.prm" --quiet > "$work/$run.log"
  "$python" - "$work/$run/result.h5" "$run" "$revolutions" "$length" <<'PY'
import json, sys, h5py
f = h5py.File(sys.argv[1], "r")
perf = dict(f["/performance"].attrs)
case = dict(f["/case"].attrs)
coupling = dict(f["/coupling"].attrs) if "/coupling" in f else {}
t = f["/time_series/time"][:]
wall = float(perf["wall_seconds"])
parts = {k: float(perf[k]) for k in ("charge_seconds", "structure_seconds", "exchange_seconds") if k in perf}
shell = float(perf["shell_seconds"]) if "shell_seconds" in perf else None
total = sum(parts.values()) if parts else wall
host = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")),
            "unknown processor")
out = {"benchmark": "coupled_mill", "host": host, "version": str(case["tumbler_version"]),
       "precision": str(case["precision"]), "liner": sys.argv[2], "length": sys.argv[4], "backend": str(case["backend"]),
       "device": str(case["device"]), "particles": int(case["particles"]),
       "time_step_s": float(case["time_step_s"]), "simulated_s": float(t[-1]),
       "revolutions_at_full_speed": float(sys.argv[3]), "wall_seconds": wall,
       "particle_steps_per_s": float(perf["particle_steps_per_s"])}
for k in ("list_builds", "wall_bin_builds", "wall_bin_build_seconds"):
    if k in perf:
        out[k] = float(perf[k])
steady = float(perf["steady_wall_seconds"])
out["steady_wall_seconds"] = steady
out["wall_seconds_per_revolution"] = steady / float(sys.argv[3])
for k, v in parts.items():
    out[k.replace("_seconds", "_share")] = v / total
if shell is not None:
    out["shell_share"] = shell / total  # part of the structure's
out.update({k: (float(v) if not isinstance(v, (str, bytes)) else str(v)) for k, v in coupling.items()})
print(json.dumps(out))
PY
done
