#!/usr/bin/env bash
# `make docs`: the API reference of include/ with Doxygen (docs/Doxyfile) into OUT/html, and a
# check that Doxygen's warning log is empty (undocumented public members, bad doc commands).
#
#   docs/doxygen_check.sh [OUT] [--only PATH...]
#
#   OUT        output directory (default build/docs; relative to the current directory)
#   --only     count only the warnings located in these files or directories (relative to the
#              repository root, e.g. include/quadlab/lti docs/namespaces.dox); the others are
#              listed per file but do not fail the check. Without --only every warning fails.
#
# The whole reference is always generated (Doxygen needs every header to resolve links); --only
# just narrows what fails. Exit status: 0 clean, 1 warnings (counted ones), 2 usage or doxygen
# missing. $DOXYGEN overrides the doxygen executable.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$root/build/docs
only=()
if [[ $# -gt 0 && $1 != --only ]]; then out=$1; shift; fi
if [[ $# -gt 0 ]]; then
  if [[ $1 != --only || $# -lt 2 ]]; then
    echo "usage: docs/doxygen_check.sh [OUT] [--only PATH...]" >&2
    exit 2
  fi
  shift
  for p in "$@"; do
    p=${p%/}
    if [[ ! -e $root/$p ]]; then
      echo "docs: --only $p: no such file or directory under $root" >&2
      exit 2
    fi
    only+=("$root/$p")
  done
fi
doxygen=${DOXYGEN:-doxygen}
if ! command -v "$doxygen" >/dev/null 2>&1; then
  echo "docs: $doxygen not found (scripts/install-deps.sh installs Debian's doxygen)" >&2
  exit 2
fi

mkdir -p "$out"
out=$(cd "$out" && pwd)
log=$out/doxygen-warnings.log
rm -f "$log"
cd "$root"
QUADLAB_DOCS_OUT="$out" "$doxygen" docs/Doxyfile
echo "docs: API reference in $out/html/index.html"

# One warning can span several lines (e.g. a list of undocumented parameters): a record starts at
# a line "FILE:LINE: ..." and takes the following lines that do not. Records without a file
# (configuration problems) always count.
summary=$(awk -v only="${only[*]-}" '
  function flush() {
    if (rec == "") return
    ok = (n_only == 0 || file == "")
    for (i = 1; i <= n_only && !ok; i++)
      if (file == prefix[i] || index(file, prefix[i] "/") == 1) ok = 1
    if (ok) { counted++; if (counted <= 20) first = first rec "\n"; per_c[file]++ }
    else { ignored++; per_i[file]++ }
    rec = ""
  }
  BEGIN { n_only = split(only, prefix, " ") }
  /^[^ ]+:[0-9]+: / { flush(); rec = $0; file = $0; sub(/:[0-9]+: .*/, "", file); next }
  rec == "" { rec = $0; file = ""; next }
  { rec = rec "\n" $0 }
  END {
    flush()
    printf "%d %d\n", counted, ignored
    printf "%s", first
    srt = "sort -rn"
    if (counted) {
      print "-- per file (failing):"; fflush()
      for (f in per_c) printf "%6d %s\n", per_c[f], (f == "" ? "(no file)" : f) | srt
      close(srt)
    }
    if (ignored) {
      print "-- per file (outside --only, not failing):"; fflush()
      for (f in per_i) printf "%6d %s\n", per_i[f], f | srt
      close(srt)
    }
  }' "$log")
read -r counted ignored <<<"$(head -1 <<<"$summary")"
details=$(tail -n +2 <<<"$summary")
if (( ${#only[@]} )); then
  echo "docs: checking only ${#only[@]} paths (--only); $ignored warnings elsewhere do not fail"
fi
if (( counted > 0 )); then
  echo "docs: $counted Doxygen warnings (the API reference must be warning-free); first ones:" >&2
  echo "$details" >&2
  echo "docs: full list in $log" >&2
  exit 1
fi
if (( ignored > 0 )); then
  echo "$details" | sed -n '/^-- per file (outside/,$p'
fi
echo "docs: no Doxygen warnings${only:+ in the checked paths}"
