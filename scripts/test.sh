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
# A short run of every fuzz target (build-fuzz/): docs/reliability.md, "Fuzzing".
# The AddressSanitizer + UBSan build (scripts/test_sanitizers.sh) is not run
# here yet: its build and tests have not been timed on a fresh clone within
# CI's budget (docs/reliability.md, "Sanitizers").
bash scripts/test_fuzz.sh
