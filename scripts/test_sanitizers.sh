#!/usr/bin/env bash
# The AddressSanitizer + UndefinedBehaviorSanitizer build (docs/reliability.md,
# "Sanitizers"): g++ (the main build's compiler), -fsanitize=address,undefined
# -fno-sanitize-recover=undefined, in build-asan/ (OMNIWBC_SANITIZE=ON: the
# libraries, the CLI and the unit tests; no benchmarks, ROS, Python; MuJoCo
# off). Runs the unit tests (ctest, leaks on), then a leak check of the CLI.
# Called by scripts/test.sh after the main build's tests.
#   OMNIWBC_JOBS   build and test jobs (default: nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${OMNIWBC_ASAN_BUILD:-build-asan}
JOBS=${OMNIWBC_JOBS:-$(nproc)}
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Leaks inside Debian's urdfdom when it refuses a malformed URDF (its own
# objects, not ours): the suppressions of the fuzz runs.
export LSAN_OPTIONS="suppressions=$(pwd)/fuzz/lsan_suppressions.txt"
t0=$(date +%s)
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=g++ \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DOMNIWBC_SANITIZE=ON -DOMNIWBC_WITH_MUJOCO=OFF
cmake --build "$BUILD" -j"$JOBS"
t1=$(date +%s)
echo "sanitizers: configure + build $((t1 - t0)) s"

# The unit tests under ASan + UBSan. Not here: the Slurm cluster test and the
# installed-package consumer (they build or start programs of their own).
ctest --test-dir "$BUILD" --output-on-failure --no-tests=error -j"$JOBS" \
  -E '^(sweep\.slurm_array|install\.find_package_consumer)$'
t2=$(date +%s)
echo "sanitizers: unit tests $((t2 - t1)) s"

# A leak check of the CLI: a few commands, each with its expected exit code
# and no sanitizer report (LeakSanitizer exits 23 on a leak).
CLI="$BUILD/omniwbc"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/short.yaml" <<'YAML'
description: "leak check: the arm moves 2 cm for 0.3 s"
robot: default
duration: 0.3
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: whole
trajectory:
  start: 0.05
  segments:
    - offset: [0.02, 0, 0]
      law: quintic
      duration: 0.2
YAML
failures=0 passed=0
run() {  # run EXPECTED_EXIT NAME ARGS...
  local want=$1 name=$2
  shift 2
  set +e
  "$CLI" "$@" > "$work/$name.out" 2> "$work/$name.err"
  local rc=$?
  set -e
  if [ "$rc" -ne "$want" ] || grep -q 'Sanitizer' "$work/$name.err"; then
    echo "FAILED: omniwbc $* (exit $rc, expected $want)"
    tail -n 40 "$work/$name.err"
    failures=$((failures + 1))
  else
    passed=$((passed + 1))
  fi
}
run 0 info info
run 0 kin kin --q "0 0 0  0 -0.5 0 -2 0 1.6 0.8" --json
run 0 sim sim "$work/short.yaml" --no-plots --quiet --out "$work/out"
run 0 safety safety check examples/safety/person_near_tool.yaml --json
run 0 identify identify com --data examples/identification/thesis_wheel_loads.yaml
run 2 missing_file sim "$work/no_such_file.yaml" --no-plots --out "$work/out2"
run 2 bad_q kin --q "1 2"
t3=$(date +%s)
echo "sanitizers: CLI leak check $((t3 - t2)) s"
echo "cli-leak-check: $passed passed, $failures failed"
[ "$failures" -eq 0 ]
