#!/usr/bin/env bash
# Installs dependencies, builds omniwbc and runs the whole test suite with ctest,
# then the sanitizer build and the fuzz targets in their own trees.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
bash scripts/install_python.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The AddressSanitizer + UBSan build of the libraries, the CLI and the unit
# tests (build-asan/, with a leak check of the CLI) and a short run of every
# fuzz target (build-fuzz/): docs/reliability.md, "Sanitizers" and "Fuzzing".
bash scripts/test_sanitizers.sh
bash scripts/test_fuzz.sh
