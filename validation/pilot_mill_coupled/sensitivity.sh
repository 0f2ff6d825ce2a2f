#!/usr/bin/env bash
# The coupled pilot validation's sensitivity study: the case (pilot_mill_coupled.prm) in the
# variants of sensitivity_variants.txt, JOBS runs at a time, each in WORK/NAME (its case file,
# log and result.h5), then sensitivity_table.py over the result files. Builds nothing.
#   validation/pilot_mill_coupled/sensitivity.sh [BUILD_DIR | TUMBLER] [WORK_DIR] [JOBS]
#                                                [REVOLUTIONS] [NAME ...]
# JOBS: runs at once (default 1; on one GPU several share the device, each with
# OMP_NUM_THREADS=2 for its host work); REVOLUTIONS: Mill/Revolutions of every run (default the
# case's 4); NAME ...: only these variants (default every one). A run already complete in
# WORK/NAME is kept, so an interrupted study goes on where it stopped.
# PYTHON: an interpreter with h5py for the table (default /usr/bin/python3).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../build}"
work="${2:-$PWD/sensitivity}"
jobs="${3:-1}"
revolutions="${4:-}"
shift $(($# < 4 ? $# : 4))
python="${PYTHON:-/usr/bin/python3}"
source "$here/../tools/run_variants.sh"
tumbler_program "$build"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "$(basename "$0"): JOBS must be a positive integer, got '$jobs'" >&2; exit 2; }
[[ -z "$revolutions" || "$revolutions" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
  { echo "$(basename "$0"): REVOLUTIONS must be a number, got '$revolutions'" >&2; exit 2; }
mkdir -p "$work"
trim() { local s="$1"; s="${s#"${s%%[![:space:]]*}"}"; echo "${s%"${s##*[![:space:]]}"}"; }

# Each variant's case file, written (and its names checked) before any run starts.
names=()
while IFS= read -r line; do
  [[ "$line" =~ ^[[:space:]]*(#|$) ]] && continue
  name="$(trim "${line%%|*}")"
  settings="${line#*|}"
  if [[ $# -gt 0 && ! " $* " =~ " $name " ]]; then continue; fi
  mkdir -p "$work/$name"
  {
    cat "$here/pilot_mill_coupled.prm"
    echo
    echo "# sensitivity.sh: variant $name"
    # Entry paths Subsection/.../Entry become nested subsection blocks.
    IFS=';' read -ra entries <<< "$settings"
    for entry in "${entries[@]}"; do
      path="$(trim "${entry%%=*}")"
      value="$(trim "${entry#*=}")"
      IFS='/' read -ra parts <<< "$path"
      [[ ${#parts[@]} -ge 2 ]] || { echo "$(basename "$0"): $name: '$path' is not Subsection/Entry" >&2; exit 2; }
      for ((k = 0; k < ${#parts[@]} - 1; ++k)); do echo "subsection ${parts[k]}"; done
      echo "  set ${parts[-1]} = $value"
      for ((k = 0; k < ${#parts[@]} - 1; ++k)); do echo "end"; done
    done
    echo "subsection Output"
    echo "  set Directory = $work/$name/out"
    echo "  set Frame interval = 0"
    echo "end"
    if [[ -n "$revolutions" ]]; then
      echo "subsection Mill"
      echo "  set Revolutions = $revolutions"
      echo "end"
    fi
  } > "$work/$name/case.prm"
  names+=("$name")
done < "$here/sensitivity_variants.txt"
for asked in "$@"; do
  [[ " ${names[*]} " =~ " $asked " ]] ||
    { echo "$(basename "$0"): no variant '$asked' in sensitivity_variants.txt" >&2; exit 2; }
done
[[ ${#names[@]} -gt 0 ]] || { echo "$(basename "$0"): no variant in sensitivity_variants.txt" >&2; exit 2; }

run_one() {
  local name="$1" dir="$work/$1"
  if [[ -f "$dir/out/result.h5" ]] && grep -q "^complete" "$dir/status" 2>/dev/null; then
    echo "$name: kept (complete)"
    return 0
  fi
  local t0=$SECONDS rc=0
  OMP_NUM_THREADS=2 "$tumbler" run --quiet "$dir/case.prm" > "$dir/log" 2>&1 || rc=$?
  if [[ $rc -eq 0 ]]; then echo "complete" > "$dir/status"; else echo "failed $rc" > "$dir/status"; fi
  echo "$name: $(cat "$dir/status") after $((SECONDS - t0)) s"
}
running=0
for name in "${names[@]}"; do
  run_one "$name" &
  running=$((running + 1))
  if [[ $running -ge $jobs ]]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait
results=()
for name in "${names[@]}"; do
  grep -q "^complete" "$work/$name/status" && results+=("$name=$work/$name/out/result.h5")
done
[[ ${#results[@]} -gt 0 ]] || { echo "$(basename "$0"): no run completed (see WORK/NAME/log)" >&2; exit 1; }
"$python" "$here/sensitivity_table.py" --tumbler "$tumbler" "${results[@]}"
