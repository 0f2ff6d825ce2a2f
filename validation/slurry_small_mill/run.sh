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
if [[ -d "$build" ]]; then tumbler="$build/tumbler"; else tumbler="$build"; fi
if [[ ! -x "$tumbler" ]]; then
  echo "run.sh: no tumbler program at $tumbler (build it first)" >&2
  exit 2
fi
tumbler="$(cd "$(dirname "$tumbler")" && pwd)/$(basename "$tumbler")"
mkdir -p "$work" && cd "$work"

# A copy of the case with Slurry/Model and Output/Directory replaced (each exactly once).
make_case() {  # MODEL DIRECTORY FILE
  sed -e "s/^\([[:space:]]*set Model[[:space:]]*=\).*/\1 $1/" \
      -e "s/^\([[:space:]]*set Directory[[:space:]]*=\).*/\1 $2/" \
      "$here/wet_small_mill.prm" > "$3"
  if [[ "$(grep -c "^[[:space:]]*set Model[[:space:]]*= $1\$" "$3")" != 1 ||
        "$(grep -c "^[[:space:]]*set Directory[[:space:]]*= $2\$" "$3")" != 1 ]]; then
    echo "run.sh: could not set Slurry/Model = $1 and Output/Directory = $2 in $3" >&2
    exit 2
  fi
}
make_case none out_dry dry_small_mill.prm
make_case sph out_wet wet_small_mill.prm

"$tumbler" run --quiet dry_small_mill.prm | tee dry.log
"$tumbler" run --quiet wet_small_mill.prm | tee wet.log
/usr/bin/python3 "$here/compare_wet_dry.py" out_dry/result.h5 out_wet/result.h5 | tee last_result.txt
