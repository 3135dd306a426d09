#!/usr/bin/env bash
# Installs omniwbc from the build tree into a scratch prefix and builds a small
# consumer project against it with find_package(omniwbc).
set -euo pipefail
build_dir=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
cmake -S "$here/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/build" > /dev/null
"$work/build/consumer" "$work/prefix/share/omniwbc/robots/rbkairos_ur5e.yaml"
