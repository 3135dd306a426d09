#!/usr/bin/env bash
# End-to-end test of a sweep on Slurm (issue 21):
#   tests/sweep/slurm_array_test.sh OMNIWBC_BINARY SCENARIO
# Starts a single-node Slurm cluster in a temporary folder (scripts/slurm/local_cluster.sh),
# runs the sweep on this machine alone, submits it again as a 3-task job array plus its
# merge job (scripts/slurm/submit_sweep.sh), and requires the merged runs.csv to be
# byte for byte the single machine's, and each shard to hold its share of the runs.
# Exit 0 passed, 1 failed, 77 skipped (not root, or no Slurm/MUNGE binaries).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 OMNIWBC_BINARY SCENARIO" >&2; exit 2; }
SHARDS=3
TIMEOUT=600  # s for both jobs to finish

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: the test cluster's daemons run as root (SlurmUser=root); this is uid $(id -u)"
  exit 77
fi
for bin in munged munge unmunge slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
  command -v "$bin" >/dev/null || { echo "SKIP: $bin not found (scripts/install_deps.sh installs Slurm and MUNGE)"; exit 77; }
done

OMNIWBC=$(realpath -- "$1")
SCENARIO=$(realpath -- "$2")
[ -x "$OMNIWBC" ] || { echo "FAIL: $1 is not an executable" >&2; exit 1; }
[ -f "$SCENARIO" ] || { echo "FAIL: no scenario file $2" >&2; exit 1; }
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
CLUSTER_SH=$ROOT/scripts/slurm/local_cluster.sh

TMP=$(mktemp -d /tmp/omniwbc-slurm-test.XXXXXX)
chmod 0755 "$TMP"  # munged wants its socket's folders searchable by all
CLUSTER=$TMP/cluster
export SLURM_CONF=$CLUSTER/slurm.conf
array_id="" merge_id=""

diagnostics() {
  echo "===== diagnostics =====" >&2
  if [ -n "$array_id" ]; then
    scontrol show job "$array_id" >&2 2>&1 || true
    [ -n "$merge_id" ] && { scontrol show job "$merge_id" >&2 2>&1 || true; }
  fi
  sinfo -N -l >&2 2>&1 || true
  local f
  for f in "$CLUSTER"/log/slurmctld.log "$CLUSTER"/log/slurmd.log "$CLUSTER"/munge/munged.log "$TMP"/out/logs/*.out; do
    [ -f "$f" ] || continue
    echo "----- $f (last 60 lines) -----" >&2
    tail -n 60 "$f" >&2
  done
}
on_exit() {
  local rc=$?
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then diagnostics; fi
  "$CLUSTER_SH" stop "$CLUSTER" >/dev/null 2>&1 || echo "warning: could not stop the cluster in $CLUSTER" >&2
  rm -rf "$TMP"
  exit "$rc"
}
trap on_exit EXIT
trap 'exit 143' TERM INT HUP  # through on_exit, which stops the cluster
fail() { echo "FAIL: $*" >&2; exit 1; }

t0=$SECONDS
"$CLUSTER_SH" start "$CLUSTER" || fail "the test cluster did not start"

# The reference: the whole sweep on this machine.
"$OMNIWBC" sweep "$SCENARIO" --out "$TMP/single" --jobs 2 --quiet || fail "omniwbc sweep on one machine exited $?"
[ -f "$TMP/single/runs.csv" ] || fail "omniwbc sweep wrote no $TMP/single/runs.csv"
runs=$(($(wc -l <"$TMP/single/runs.csv") - 1))
[ "$runs" -ge 1 ] || fail "the single run's runs.csv has no run"

# The same sweep as a job array and its merge job. Jobs start in another folder.
ids=$(cd / && OMNIWBC=$OMNIWBC "$ROOT/scripts/slurm/submit_sweep.sh" "$SCENARIO" "$TMP/out" "$SHARDS" \
  --cpus-per-task=1) || fail "submit_sweep.sh failed"
read -r array_id merge_id <<<"$ids"
[[ $array_id =~ ^[0-9]+$ && $merge_id =~ ^[0-9]+$ ]] || fail "submit_sweep.sh printed '$ids', not two job ids"
echo "submitted array job $array_id and merge job $merge_id"

# Wait until neither job is pending or running (no accounting: no sacct).
deadline=$((SECONDS + TIMEOUT))
while [ -n "$(squeue -h -j "$array_id,$merge_id" -t PD,R,CG,CF,S -o %i 2>/dev/null)" ]; do
  ((SECONDS < deadline)) || { scancel "$array_id" "$merge_id" || true; fail "the jobs did not finish in $TIMEOUT s"; }
  sleep 1
done

# Their end states, while slurmctld still knows them (MinJobAge=300 s).
states=$(scontrol -o show job "$array_id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' || true)
if [ -n "$states" ]; then
  [ "$(grep -c . <<<"$states")" -eq "$SHARDS" ] || fail "the array has not $SHARDS tasks: $states"
  ! grep -qv 'JobState=COMPLETED' <<<"$states" || fail "an array task did not complete: $(tr '\n' ' ' <<<"$states")"
fi
mstate=$(scontrol -o show job "$merge_id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' || true)
[ -z "$mstate" ] || [ "$mstate" = JobState=COMPLETED ] || fail "the merge job ended in $mstate"
[ -f "$TMP/out/merged/runs.csv" ] || fail "the merge job wrote no $TMP/out/merged/runs.csv"

# The merged runs are the single machine's, byte for byte.
cmp "$TMP/single/runs.csv" "$TMP/out/merged/runs.csv" || fail "merged runs.csv differs from the single machine's"

# Shard K holds the runs i < runs with i % SHARDS == K: its share, with the same header,
# and together the shards hold exactly the single machine's rows.
for ((k = 0; k < SHARDS; k++)); do
  f=$TMP/out/shard-$k/runs.csv
  [ -f "$f" ] || fail "no $f"
  want=$(((runs - k + SHARDS - 1) / SHARDS))
  have=$(($(wc -l <"$f") - 1))
  [ "$have" -eq "$want" ] || fail "shard $k has $have runs, not $want of $runs"
  [ "$(head -n 1 "$f")" = "$(head -n 1 "$TMP/single/runs.csv")" ] || fail "shard $k's header differs"
done
cmp <(for ((k = 0; k < SHARDS; k++)); do tail -n +2 "$TMP/out/shard-$k/runs.csv"; done | LC_ALL=C sort) \
  <(tail -n +2 "$TMP/single/runs.csv" | LC_ALL=C sort) || fail "the shards' rows are not the single machine's"

echo "PASS: $runs runs in $SHARDS Slurm array tasks merged equal to one machine's ($((SECONDS - t0)) s)"
