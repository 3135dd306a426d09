#!/usr/bin/env bash
# The libFuzzer targets (docs/reliability.md, "Fuzzing"): clang-19 with
# -fsanitize=fuzzer,address,undefined, in build-fuzz/ (OMNIWBC_FUZZ=ON: the
# libraries and fuzz/; no tests, benchmarks, ROS, Python; MuJoCo off). Each
# target fuzzes OMNIWBC_FUZZ_SECONDS (default 20) from its seeds with
# -seed=1, as the ctest test fuzz.<target>; a crash, a sanitizer report or a
# broken contract fails it. Called by scripts/test.sh.
#   OMNIWBC_JOBS   build jobs and fuzzers run at once (default: nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${OMNIWBC_FUZZ_BUILD:-build-fuzz}
JOBS=${OMNIWBC_JOBS:-$(nproc)}
SECONDS_EACH=${OMNIWBC_FUZZ_SECONDS:-20}
t0=$(date +%s)
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++-19 \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DOMNIWBC_FUZZ=ON -DOMNIWBC_WITH_MUJOCO=OFF \
  -DOMNIWBC_FUZZ_SECONDS="$SECONDS_EACH"
cmake --build "$BUILD" --target omniwbc_fuzzers -j"$JOBS"
t1=$(date +%s)
echo "fuzz: configure + build $((t1 - t0)) s"
ctest --test-dir "$BUILD" --output-on-failure --no-tests=error -j"$JOBS" -R '^fuzz\.'
t2=$(date +%s)
echo "fuzz: run $((t2 - t1)) s ($SECONDS_EACH s per target)"
