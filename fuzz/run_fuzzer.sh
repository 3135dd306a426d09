#!/usr/bin/env bash
# Runs one libFuzzer target for a fixed time from its seeds (the ctest tests
# fuzz.* of build-fuzz/, scripts/test_fuzz.sh; docs/reliability.md "Fuzzing").
#   run_fuzzer.sh FUZZER SECONDS WORK_DIR SEED_DIR...
# The corpus grows in WORK_DIR/corpus (emptied first, so a run is repeatable:
# -seed=1); a crash, a sanitizer report, a broken contract (__builtin_trap),
# a timeout (25 s for one input) or an out-of-memory (2 GB) fails the test,
# with the input saved as WORK_DIR/crash-*, timeout-* or oom-*.
# OMNIWBC_FUZZ_KEEP_CORPUS=1 keeps the corpus of an earlier run (longer runs).
set -euo pipefail
fuzzer=$1 seconds=$2 work=$3
shift 3
if [ "${OMNIWBC_FUZZ_KEEP_CORPUS:-0}" != 1 ]; then rm -rf "$work"; fi
mkdir -p "$work/corpus"
seeds=()
for d in "$@"; do
  if [ -d "$d" ]; then seeds+=("$d"); fi
done
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Leaks inside Debian's urdfdom on malformed URDF (fuzz/lsan_suppressions.txt).
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$(cd "$(dirname "$0")" && pwd)/lsan_suppressions.txt}"
set +e
"$fuzzer" -seed=1 -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -max_len=65536 \
  -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "${seeds[@]}" > "$work/log.txt" 2>&1
rc=$?
set -e
# The figures (docs/reliability.md): executions, coverage, features, corpus.
grep -E '^#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb|cov:' "$work/log.txt" | tail -n 3
if [ "$rc" -ne 0 ]; then
  echo "FAILED ($rc): $(basename "$fuzzer"); the last lines of $work/log.txt:"
  tail -n 60 "$work/log.txt"
  ls "$work"/crash-* "$work"/timeout-* "$work"/oom-* "$work"/leak-* 2>/dev/null || true
  exit 1
fi
echo "passed: $(basename "$fuzzer"), $seconds s"
