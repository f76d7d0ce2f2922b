#!/usr/bin/env bash
# One shard of a ptolife plan, as one task of a Slurm job array. Submitted by `submit`, which
# sets the variables below; by hand:
#
#   sbatch --array=0-$((N-1))%M --cpus-per-task=C \
#     --export=ALL,PTOLIFE_PIPELINE=$PWD/pipeline.yaml,PTOLIFE_SHARDS=$PWD/shards,PTOLIFE_SHARD_COUNT=N \
#     sweep.sbatch
#
# The array must be numbered from 0: task K runs shard K of PTOLIFE_SHARD_COUNT, so that a
# resubmission of some indices (`--array=1,4`) still runs shards 1 and 4 of N.
#SBATCH --job-name=ptolife-shard
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

: "${PTOLIFE:=ptolife}"
: "${PTOLIFE_PIPELINE:?set PTOLIFE_PIPELINE to the pipeline file (on the shared filesystem)}"
: "${PTOLIFE_SHARDS:?set PTOLIFE_SHARDS to the folder of the shard folders (shared filesystem)}"
: "${PTOLIFE_SHARD_COUNT:?set PTOLIFE_SHARD_COUNT to the number of shards}"

# --resume keeps the cases a previous attempt of this shard already vouched for: a requeued or
# resubmitted task redoes only what is missing or corrupt.
exec "$PTOLIFE" run "$PTOLIFE_PIPELINE" --shard-from-env --resume \
  --out "$PTOLIFE_SHARDS/shard-$SLURM_ARRAY_TASK_ID" \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
