#!/usr/bin/env bash
# Installs omniwbc from the build tree into a scratch prefix and builds a small
# consumer project against it with find_package(omniwbc COMPONENTS core io
# mujoco): one program per component, the core one at C++17.
set -euo pipefail
build_dir=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
cmake -S "$here/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work.configure.log" 2>&1 || { cat "$work.configure.log"; exit 1; }
cmake --build "$work/build" > "$work.build.log" 2>&1 || { cat "$work.build.log"; exit 1; }
"$work/build/consumer_core"
"$work/build/consumer" "$work/prefix/share/omniwbc/robots/rbkairos_ur5e.yaml"
if [ -n "${OMNIWBC_EXPECT_MUJOCO:-1}" ] && [ "${OMNIWBC_EXPECT_MUJOCO:-1}" != 0 ]; then
  "$work/build/consumer_mujoco" "$work/prefix/share/omniwbc/robots/rbkairos_panda.yaml"
fi
