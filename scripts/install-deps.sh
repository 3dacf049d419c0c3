#!/usr/bin/env bash
# Installs the Debian packages quadlab needs, and only those that are missing.
# Idempotent: a second run installs nothing and does not touch the network.
#   scripts/install-deps.sh            build + test dependencies
#   scripts/install-deps.sh --golden   also Octave/scipy, used only to regenerate golden values
#   scripts/install-deps.sh --fuzz     also clang/libFuzzer, used only by make fuzz
set -euo pipefail

packages=(
  build-essential cmake ccache pkg-config
  libeigen3-dev        # linear algebra (dense matrices, Schur, SVD, LU)
  libcli11-dev         # command-line parsing
  nlohmann-json3-dev   # JSON in and out of the CLI
  libyaml-cpp-dev      # study files (YAML with line numbers for error messages)
  libfmt-dev           # formatting of messages and tables
  libgtest-dev libgmock-dev  # unit tests
  libbenchmark-dev     # benchmarks under bench/
  gnuplot-nox          # figures (SVG/PNG) for the reports
  nodejs               # runs the report browser test (tests/report/browser_check.mjs, playwright-core)
  pybind11-dev python3-dev python3-numpy  # Python bindings (python/): module build, numpy arrays, Python tests
  doxygen              # API reference (make docs, docs/Doxyfile), warning-free check
  gcc-avr binutils-avr avr-libc arduino-core-avr  # make firmware: the rig's ATmega328P sketch (avr-g++, Debian's Arduino core + Wire)
  simavr libsimavr-dev libsimavrparts1  # quadlab pil: the firmware processor-in-the-loop on a simulated ATmega328P
)
if [[ "${1:-}" == "--golden" ]]; then
  packages+=(octave octave-control python3-scipy python3-numpy)
fi

if [[ " $* " == *" --fuzz "* ]]; then
  # make fuzz (fuzz/run.sh): clang++-14 with libFuzzer and its ASan/UBSan runtimes; not needed by make test
  packages+=(clang-14 libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Report browser test (tests/report): Debian's chromium, driven headless by playwright-core from
# npm (pinned in tests/report/package-lock.json; it downloads no browser of its own). chromium is
# installed on its own so that a machine where it cannot be installed still builds and tests:
# the browser test then reports SKIP (and only then). npm comes with nodesource's nodejs; Debian's
# nodejs needs the separate npm package.
here=$(cd "$(dirname "$0")/.." && pwd)
if ! dpkg-query -W -f='${Status}' chromium 2>/dev/null | grep -q "install ok installed"; then
  echo "install-deps: installing chromium (report browser test)"
  { $SUDO apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends chromium; } ||
    echo "install-deps: WARNING: chromium could not be installed; the report browser test will be skipped"
fi
if ! command -v npm >/dev/null; then
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends npm
fi
if [[ ! -f "$here/tests/report/node_modules/playwright-core/package.json" ]]; then
  echo "install-deps: npm ci in tests/report (playwright-core)"
  npm ci --prefix "$here/tests/report" --no-audit --no-fund --loglevel=error
fi
