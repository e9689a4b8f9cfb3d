#!/usr/bin/env bash
# The job that runs once every array task has finished (submit makes it depend on the whole
# array): merges $OUT/shard-*/ensemble.json, sweep.json or bodies.json into $OUT/merged/. The arguments are
# merge's own (--seed and --noise-resamples for an ensemble, as the shards had them).
#SBATCH --job-name=scatter-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=slurm-%x-%j.out
set -euo pipefail
file=ensemble.json
[ "$KIND" = sweep ] && file=sweep.json
[ "$KIND" = bodies ] && file=bodies.json
exec "$SCATTER" merge "$OUT"/shard-*/"$file" "$@" --out "$OUT/merged"
