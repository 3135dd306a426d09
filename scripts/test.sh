#!/usr/bin/env bash
# Installs dependencies, builds omniwbc and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
bash scripts/install_python.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
