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
# The library, the CLI and the unit tests under AddressSanitizer + UBSan
# (build-asan/), then a leak check of the CLI: docs/reliability.md, "Sanitizers".
bash scripts/test_sanitizers.sh
# A short run of every fuzz target (build-fuzz/): docs/reliability.md, "Fuzzing".
bash scripts/test_fuzz.sh
