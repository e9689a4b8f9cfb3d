#!/usr/bin/env bash
# One job of a sharded `scatter design` (submitted by `submit design`, which sets SCATTER and
# OUT; the arguments are the design's own). As an array task, shard $SLURM_ARRAY_TASK_ID of
# $SLURM_ARRAY_TASK_COUNT scores its share of the first generation not yet scored whole, into
# its journal in $OUT (every shard reads the others' there), and stops. As a single job, after
# the last round, it is the run without --shard that finds every score in the journals,
# verifies the layout on fresh trials and writes the files into $OUT. Everything runs with
# --resume: a requeued task goes on from the journals.
#SBATCH --job-name=scatter-design
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail
threads="${SLURM_CPUS_PER_TASK:-1}"
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  exec "$SCATTER" design "$@" --threads "$threads" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" --out "$OUT" --resume
fi
exec "$SCATTER" design "$@" --threads "$threads" --out "$OUT" --resume
