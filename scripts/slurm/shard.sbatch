#!/usr/bin/env bash
# One array task: shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT of a `scatter ensemble`,
# `scatter sweep` or `scatter bodies` (KIND), written to $OUT/shard-<task>/. Submitted by `submit`, which sets
# SCATTER, KIND and OUT; the arguments are the subcommand's own (--trials, --seed, ...).
# The defaults below are overridden by submit's options or by sbatch's own. Each shard runs
# with --resume: a requeued or resubmitted task continues from its journal
# (OUT/shard-<task>/journal.jsonl) instead of starting again, and starts afresh if it has none.
#SBATCH --job-name=scatter-shard
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail
i="$SLURM_ARRAY_TASK_ID"
n="$SLURM_ARRAY_TASK_COUNT"
exec "$SCATTER" "$KIND" "$@" --threads "${SLURM_CPUS_PER_TASK:-1}" --shard "$i/$n" \
  --out "$OUT/shard-$i" --resume
