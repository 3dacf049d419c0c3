#!/usr/bin/env bash
# `make docs`: the API reference of include/ with Doxygen (docs/Doxyfile) into OUT/html, and a
# check that Doxygen's warning log is empty (undocumented public members, bad doc commands).
#   docs/doxygen_check.sh [OUT]      (default build/docs; run from anywhere)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/docs}
mkdir -p "$out"
out=$(cd "$out" && pwd)
cd "$root"
QUADLAB_DOCS_OUT="$out" doxygen docs/Doxyfile
log="$out/doxygen-warnings.log"
echo "docs: API reference in $out/html/index.html"
if [[ -s "$log" ]]; then
  n=$(wc -l < "$log")
  echo "docs: $n Doxygen warnings (the API reference must be warning-free); first ones:" >&2
  head -20 "$log" >&2
  echo "docs: full list in $log; per header:" >&2
  sed 's/:[0-9]*: .*//' "$log" | sort | uniq -c | sort -rn >&2
  exit 1
fi
echo "docs: no Doxygen warnings"
