#!/usr/bin/env bash
# Runs the bundled examples and studies with the real CLI and writes their results under OUT.
#   scripts/run-studies.sh BIN OUT
set -euo pipefail
bin=${1:?usage: run-studies.sh BIN OUT}
out=${2:?usage: run-studies.sh BIN OUT}
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out/systems"

run() {  # run NAME ARGS...: writes OUT/NAME.json atomically
  local name=$1; shift
  local dest="$out/$name.json"
  mkdir -p "$(dirname "$dest")"
  "$bin" --pretty "$@" > "$dest.tmp"
  mv "$dest.tmp" "$dest"
  echo "  wrote $dest"
}

echo "quadlab: example systems"
for sys in "$here"/examples/systems/*.json; do
  name=$(basename "$sys" .json)
  run "systems/$name.poles" lti poles --in "$sys"
  run "systems/$name.ctrb" lti ctrb --in "$sys"
  # LTI core (issue 2): discretizations, step response and step metrics of each example system.
  for method in zoh tustin foh; do
    run "systems/$name.c2d-$method-10ms" lti c2d --in "$sys" --method "$method" --ts 0.01
  done
  run "systems/$name.step" lti step --in "$sys"
  run "systems/$name.stepinfo" lti stepinfo --in "$sys"
done

echo "quadlab: rig-1dof study (thesis 000)"
"$bin" run "$here/examples/rig-1dof/study.yaml" --out "$out/rig-1dof" > /dev/null
echo "  wrote $out/rig-1dof/results.json, report.html, figures/ (Figures 12-19, SVG+PNG+CSV)"

echo "quadlab: hover-6dof study (thesis 001)"
"$bin" run "$here/examples/hover-6dof/study.yaml" --out "$out/hover-6dof" > /dev/null
echo "  wrote $out/hover-6dof/results.json, report.html, figures/"

# Monte Carlo robustness (issue 8): 200 runs of the hover-6dof campaign, both cores (a few
# seconds on a quiet 2-core machine; docs/montecarlo.md).
echo "quadlab: hover-6dof Monte Carlo campaign (200 runs)"
"$bin" montecarlo "$here/examples/montecarlo/hover-6dof-campaign.yaml" --runs 200 --seed 1 \
  --out "$out/montecarlo" > /dev/null
echo "  wrote $out/montecarlo/results.json, runs.json, figures/"

# Last: the index page linking every OUT/*/report.html written above (report_commands.cc).
echo "quadlab: report index"
"$bin" report index --out "$out" > /dev/null
echo "  wrote $out/index.html"
