#!/usr/bin/env bash
# Reruns the pilot-mill rigid-liner validation (two runs: E and 2E) and prints the
# comparison. Takes about an hour on two cores (CPU backend); uses CUDA where built and present.
#   validation/pilot_mill_rigid/run.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../build}"
work="${2:-$PWD/pilot_mill_rigid}"
mkdir -p "$work" && cd "$work"
cp "$here"/pilot_mill_rigid.prm "$here"/pilot_mill_rigid_stiff.prm .
"$build/tumbler" run --quiet pilot_mill_rigid.prm
"$build/tumbler" run --quiet pilot_mill_rigid_stiff.prm
/usr/bin/python3 "$here/compare.py" out_E1e8/result.h5 out_E2e8/result.h5 --out .
