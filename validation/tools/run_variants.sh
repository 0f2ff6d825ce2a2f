# Sourced by the validation scripts that run one case in variants (bash):
#   tumbler_program BUILD_DIR_OR_PROGRAM   sets $tumbler (an absolute path) or exits 2
#   case_variant CASE ENTRY VALUE DIRECTORY FILE
# writes FILE, a copy of CASE with `set ENTRY = VALUE` and `set Directory = DIRECTORY` (each
# entry must occur exactly once in CASE), or exits 2 naming what it could not set.

tumbler_program() {
  local build="$1"
  if [[ -d "$build" ]]; then tumbler="$build/tumbler"; else tumbler="$build"; fi
  if [[ ! -x "$tumbler" ]]; then
    echo "$(basename "$0"): no tumbler program at $tumbler (build it first)" >&2
    exit 2
  fi
  tumbler="$(cd "$(dirname "$tumbler")" && pwd)/$(basename "$tumbler")"
}

case_variant() {
  local case="$1" entry="$2" value="$3" directory="$4" file="$5"
  sed -e "s/^\([[:space:]]*set $entry[[:space:]]*=\).*/\1 $value/" \
      -e "s/^\([[:space:]]*set Directory[[:space:]]*=\).*/\1 $directory/" \
      "$case" > "$file"
  if [[ "$(grep -c "^[[:space:]]*set $entry[[:space:]]*= $value\$" "$file")" != 1 ||
        "$(grep -c "^[[:space:]]*set Directory[[:space:]]*= $directory\$" "$file")" != 1 ]]; then
    echo "$(basename "$0"): could not set $entry = $value and Output/Directory = $directory" \
         "in $file" >&2
    exit 2
  fi
}
