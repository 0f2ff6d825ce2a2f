#!/usr/bin/env bash
# The same small mill dry and wet (Slurry/Model = none, then sph), one after the other, then
# compare_wet_dry.py (the table of power, the pulp's share, toe and shoulder, where the pulp is
# and the collision spectra; written to last_result.txt). Builds nothing. About an hour a
# revolution of the wet run on two CPU cores (Mill/Revolutions in the case: 0.5).
#   validation/slurry_small_mill/run.sh [BUILD_DIR | TUMBLER] [WORK_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../build}"
work="${2:-$PWD/slurry_small_mill}"
source "$here/../tools/run_variants.sh"
tumbler_program "$build"
mkdir -p "$work" && cd "$work"

case_variant "$here/wet_small_mill.prm" Model none out_dry dry_small_mill.prm
case_variant "$here/wet_small_mill.prm" Model sph out_wet wet_small_mill.prm

"$tumbler" run --quiet dry_small_mill.prm | tee dry.log
"$tumbler" run --quiet wet_small_mill.prm | tee wet.log
/usr/bin/python3 "$here/compare_wet_dry.py" out_dry/result.h5 out_wet/result.h5 | tee last_result.txt
