#!/usr/bin/env bash
# Generates the rig sketch from a design and builds it for the ATmega328P:
#   firmware/make-firmware.sh QUADLAB_BIN DESIGN.yaml OUT_DIR
# → OUT_DIR/sketch/ (the Arduino sketch), OUT_DIR/build/quadlab_rig.{elf,hex}, avr-size output.
set -euo pipefail
bin=${1:?usage: make-firmware.sh QUADLAB_BIN DESIGN.yaml OUT_DIR}
design=${2:?usage: make-firmware.sh QUADLAB_BIN DESIGN.yaml OUT_DIR}
out=${3:?usage: make-firmware.sh QUADLAB_BIN DESIGN.yaml OUT_DIR}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
"$bin" --pretty firmware "$design" --out "$out/sketch" > "$out/firmware.json.tmp"
mv "$out/firmware.json.tmp" "$out/firmware.json"
bash "$here/build.sh" "$out/sketch" "$out/build"
