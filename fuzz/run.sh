#!/usr/bin/env bash
# Builds the libFuzzer targets (separate configure, clang++-14) and runs each for SECONDS.
#   fuzz/run.sh [SECONDS] [TARGET...]      (targets: table json study; default all)
# Environment: FUZZ_BUILD (build directory, default build/fuzz), FUZZ_CXX (default clang++-14),
# FUZZ_NICE (nice level of the fuzzing processes, default 0).
# New corpus entries go to $FUZZ_BUILD/work/<target> (the committed seeds in fuzz/corpus/<target>
# are only read); crashing inputs to $FUZZ_BUILD/artifacts/. Each target's libFuzzer log is
# $FUZZ_BUILD/fuzz_<target>.log; the last lines (executions, peak memory) are printed. Exits
# non-zero on a finding. Keep a crashing input as a regression file under tests/bad_inputs/
# (or fuzz/corpus/<target>/) once it is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
seconds="${1:-60}"
shift || true
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then targets=(table json study); fi

build="${FUZZ_BUILD:-build/fuzz}"
[[ "$build" = /* ]] || build="$root/$build"
cxx="${FUZZ_CXX:-clang++-14}"
cmake -S fuzz -B "$build" -DCMAKE_CXX_COMPILER="$cxx" >/dev/null
bins=()
for t in "${targets[@]}"; do bins+=("fuzz_$t"); done
cmake --build "$build" -j2 --target "${bins[@]}" >/dev/null

status=0
for t in "${targets[@]}"; do
  mkdir -p "$build/work/$t" "$build/artifacts"
  extra=()
  case "$t" in
    table) max_len=16384 ;;
    study) max_len=8192; extra=(-dict="$root/fuzz/study.dict") ;;
    *) max_len=4096 ;;
  esac
  echo "== fuzz_$t for ${seconds}s"
  if ! nice -n "${FUZZ_NICE:-0}" "$build/fuzz_$t" -max_total_time="$seconds" -max_len="$max_len" \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "${extra[@]}" \
      -artifact_prefix="$build/artifacts/$t-" \
      "$build/work/$t" "$root/fuzz/corpus/$t" 2>"$build/fuzz_$t.log"; then
    echo "fuzz_$t: FOUND A CRASH (see $build/fuzz_$t.log and $build/artifacts/)"
    tail -n 40 "$build/fuzz_$t.log"
    status=1
  fi
  grep -E "^Done|stat::number_of_executed_units|stat::peak_rss|stat::new_units_added" "$build/fuzz_$t.log" || true
done
exit $status
