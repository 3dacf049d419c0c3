#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and runs a downstream
# project that uses find_package(quadlab CONFIG REQUIRED); also checks the pkg-config file.
set -euo pipefail
build_dir=${1:?build dir}
src_dir=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$src_dir/downstream" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/downstream"
PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --modversion quadlab
test -x "$work/prefix/bin/quadlab"
