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
if [[ -d "$build" ]]; then tumbler="$build/tumbler"; else tumbler="$build"; fi
if [[ ! -x "$tumbler" ]]; then
  echo "run.sh: no tumbler program at $tumbler (build it first)" >&2
  exit 2
fi
tumbler="$(cd "$(dirname "$tumbler")" && pwd)/$(basename "$tumbler")"
mkdir -p "$work" && cd "$work"

# A copy of the case with Coupling/Liner and Output/Directory replaced (each exactly once).
make_case() {  # LINER DIRECTORY FILE
  sed -e "s/^\([[:space:]]*set Liner[[:space:]]*=\).*/\1 $1/" \
      -e "s/^\([[:space:]]*set Directory[[:space:]]*=\).*/\1 $2/" \
      "$here/pilot_mill_coupled.prm" > "$3"
  if [[ "$(grep -c "^[[:space:]]*set Liner[[:space:]]*= $1\$" "$3")" != 1 ||
        "$(grep -c "^[[:space:]]*set Directory[[:space:]]*= $2\$" "$3")" != 1 ]]; then
    echo "run.sh: could not set Coupling/Liner = $1 and Output/Directory = $2 in $3" >&2
    exit 2
  fi
}
make_case deformable out_deformable pilot_mill_coupled_deformable.prm
make_case rigid out_rigid pilot_mill_coupled_rigid.prm

"$tumbler" run --quiet pilot_mill_coupled_deformable.prm
"$tumbler" run --quiet pilot_mill_coupled_rigid.prm
/usr/bin/python3 "$here/compare.py" out_deformable/result.h5 out_rigid/result.h5 --out .
