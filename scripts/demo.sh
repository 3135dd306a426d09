#!/usr/bin/env bash
# Installs dependencies, builds omniwbc and runs the default demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target omniwbc_cli omniwbc_python
bash scripts/install_python.sh
# --force: a second run replaces the first one's report (only the files omniwbc wrote).
./build/omniwbc demo --force "$@"
