#!/usr/bin/env bash
# Reruns the pilot-mill coupled validation: the case with the deformable rubber liner and the
# same case with a rigid liner (Coupling/Liner = rigid), one after the other, then compare.py
# (prints the table, writes last_result.txt and validation.png; its exit code is this
# script's). Builds nothing. Several hours on a few CPU cores; uses CUDA where built and present.
#   validation/pilot_mill_coupled/run.sh [BUILD_DIR | TUMBLER] [WORK_DIR]
# BUILD_DIR holds the tumbler program (default: the build folder next to validation/); a path
# to the program itself is taken as well.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../build}"
work="${2:-$PWD/pilot_mill_coupled}"
source "$here/../tools/run_variants.sh"
tumbler_program "$build"
mkdir -p "$work" && cd "$work"

case_variant "$here/pilot_mill_coupled.prm" Liner deformable out_deformable pilot_mill_coupled_deformable.prm
case_variant "$here/pilot_mill_coupled.prm" Liner rigid out_rigid pilot_mill_coupled_rigid.prm

"$tumbler" run --quiet pilot_mill_coupled_deformable.prm
"$tumbler" run --quiet pilot_mill_coupled_rigid.prm
/usr/bin/python3 "$here/compare.py" out_deformable/result.h5 out_rigid/result.h5 --out .
