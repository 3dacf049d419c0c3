#!/usr/bin/env bash
# Builds the libFuzzer targets (separate configure in build/fuzz, clang++-14) and runs each for
# SECONDS.   fuzz/run.sh [SECONDS] [TARGET...]      (targets: table json; default all)
# New corpus entries go to build/fuzz/work/<target> (the committed seeds in fuzz/corpus/<target>
# are only read); crashing inputs to build/fuzz/artifacts/. Exits non-zero on a finding.
# Keep a crashing input as a regression file under tests/bad_inputs/ once it is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then targets=(table json); fi

cxx="${FUZZ_CXX:-clang++-14}"
cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER="$cxx" >/dev/null
cmake --build build/fuzz -j2 >/dev/null

status=0
for t in "${targets[@]}"; do
  mkdir -p "build/fuzz/work/$t" build/fuzz/artifacts
  case "$t" in
    table) max_len=16384 ;;
    *) max_len=4096 ;;
  esac
  echo "== fuzz_$t for ${seconds}s"
  if ! "build/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="build/fuzz/artifacts/$t-" \
      "build/fuzz/work/$t" "fuzz/corpus/$t" 2>"build/fuzz/fuzz_$t.log"; then
    echo "fuzz_$t: FOUND A CRASH (see build/fuzz/fuzz_$t.log and build/fuzz/artifacts/)"
    status=1
  fi
  grep -E "^Done|stat::number_of_executed_units|stat::peak_rss" "build/fuzz/fuzz_$t.log" || true
done
exit $status
