#!/usr/bin/env bash
# Joins the shard folders OUT/shard-* of an omniwbc sweep into OUT/merged:
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/merge.sbatch OUT
# `omniwbc sweep merge` refuses (exit 2) a run that is missing or in two shards.
# The binary is $OMNIWBC, default `omniwbc` on PATH (sbatch passes the environment).
#SBATCH --job-name=omniwbc-merge
set -euo pipefail
OUT=${1:?usage: sbatch merge.sbatch OUT}
OMNIWBC=${OMNIWBC:-omniwbc}
shopt -s nullglob
shards=("$OUT"/shard-*)
[ ${#shards[@]} -gt 0 ] || { echo "omniwbc merge: no shard folder in $OUT" >&2; exit 2; }
echo "omniwbc sweep merge: ${#shards[@]} shard(s) of $OUT on $(hostname)"
exec "$OMNIWBC" sweep merge --out "$OUT/merged" "${shards[@]}"
