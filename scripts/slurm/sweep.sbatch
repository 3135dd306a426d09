#!/usr/bin/env bash
# One shard of an omniwbc sweep, as one task of a Slurm job array:
#   sbatch --array=0-$((SHARDS-1)) [--cpus-per-task=C] scripts/slurm/sweep.sbatch SCENARIO OUT [SHARDS [SWEEP_OPTION...]]
# Task K runs the sweep's runs i with i % SHARDS == K into OUT/shard-K (runs.csv,
# sweep.json), with as many threads (--jobs) as the task has CPUs (--cpus-per-task).
# SHARDS defaults to the array's task count; give it whenever only some tasks are
# submitted (say --array=3,5 to redo two failed shards), as that count is then wrong.
# Options after SHARDS (e.g. --resume) go to `omniwbc sweep` as they are.
# The binary is $OMNIWBC, default `omniwbc` on PATH (sbatch passes the environment).
# scripts/slurm/submit_sweep.sh submits the array and the merge job for you.
#SBATCH --job-name=omniwbc-sweep
set -euo pipefail
usage="usage: sbatch --array=0-N sweep.sbatch SCENARIO OUT [SHARDS [SWEEP_OPTION...]]"
SCENARIO=${1:?$usage}
OUT=${2:?$usage}
: "${SLURM_ARRAY_TASK_ID:?not a task of a job array ($usage)}"
SHARDS=${3:-$SLURM_ARRAY_TASK_COUNT}
shift $(($# < 3 ? $# : 3))
OMNIWBC=${OMNIWBC:-omniwbc}
echo "omniwbc sweep: shard $SLURM_ARRAY_TASK_ID/$SHARDS of $SCENARIO on $(hostname)," \
  "${SLURM_CPUS_PER_TASK:-1} CPU(s), job ${SLURM_ARRAY_JOB_ID}_$SLURM_ARRAY_TASK_ID"
exec "$OMNIWBC" sweep "$SCENARIO" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" \
  --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet "$@"
