#!/usr/bin/env bash
# Submits an omniwbc sweep to Slurm: a job array of SHARDS tasks (scripts/slurm/sweep.sbatch),
# then a merge job (scripts/slurm/merge.sbatch) that starts once every task succeeded:
#   scripts/slurm/submit_sweep.sh SCENARIO OUT SHARDS [sbatch option...]
# e.g. submit_sweep.sh scenarios/x.yaml /scratch/x 16 --partition=cpu --cpus-per-task=8 --time=2:00:00
# The sbatch options go to both jobs (the merge job gets one CPU). Shard K's results
# land in OUT/shard-K, the merged ones in OUT/merged, the jobs' output in OUT/logs.
# The binary is $OMNIWBC, default `omniwbc` on PATH; the jobs get its full path.
# Prints "ARRAY_JOB_ID MERGE_JOB_ID" on stdout.
set -euo pipefail
usage="usage: $0 SCENARIO OUT SHARDS [sbatch option...]"
[ $# -ge 3 ] || { echo "$usage" >&2; exit 2; }
SCENARIO=$1 OUT=$2 SHARDS=$3
shift 3
[[ $SHARDS =~ ^[1-9][0-9]*$ ]] || { echo "submit_sweep: SHARDS must be a positive integer, not '$SHARDS'" >&2; exit 2; }
[ -f "$SCENARIO" ] || { echo "submit_sweep: no scenario file $SCENARIO" >&2; exit 2; }
OMNIWBC=$(command -v "${OMNIWBC:-omniwbc}") \
  || { echo "submit_sweep: omniwbc not found (load its module, or set OMNIWBC to its path)" >&2; exit 2; }
export OMNIWBC
here=$(cd "$(dirname "$0")" && pwd)

# The jobs may start in another folder: give them absolute paths.
SCENARIO=$(realpath -- "$SCENARIO")
mkdir -p "$OUT/logs"
OUT=$(cd "$OUT" && pwd)
if compgen -G "$OUT/shard-*" >/dev/null; then
  echo "submit_sweep: $OUT already holds shard folders; use a new OUT (to redo shards see docs/sweeps.md)" >&2
  exit 2
fi

# --parsable prints "id" or "id;cluster".
array_id=$(sbatch --parsable --array=0-$((SHARDS - 1)) --output="$OUT/logs/sweep-%A_%a.out" "$@" \
  "$here/sweep.sbatch" "$SCENARIO" "$OUT" "$SHARDS")
array_id=${array_id%%;*}
# afterok: only if every task exits 0; a failed task cancels the merge (kill-on-invalid-dep).
merge_id=$(sbatch --parsable "$@" --cpus-per-task=1 --output="$OUT/logs/merge-%j.out" \
  --dependency=afterok:"$array_id" --kill-on-invalid-dep=yes "$here/merge.sbatch" "$OUT")
merge_id=${merge_id%%;*}
echo "submit_sweep: array job $array_id ($SHARDS shards of $SCENARIO into $OUT/shard-*)," \
  "merge job $merge_id (into $OUT/merged); output in $OUT/logs" >&2
echo "$array_id $merge_id"
