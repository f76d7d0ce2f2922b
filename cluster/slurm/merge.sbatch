#!/usr/bin/env bash
# The merge of a ptolife plan's shards into one output folder; submitted by `submit` with
# `--dependency=afterok:<array job>`, so it runs once every shard has succeeded. `ptolife merge`
# checks the shards cover the plan exactly once and exits 2, writing nothing, if not: its log
# names the cases and the array indices to resubmit.
#SBATCH --job-name=ptolife-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail

: "${PTOLIFE:=ptolife}"
: "${PTOLIFE_SHARDS:?set PTOLIFE_SHARDS to the folder of the shard folders}"
: "${PTOLIFE_MERGED:?set PTOLIFE_MERGED to the output folder}"

exec "$PTOLIFE" merge "$PTOLIFE_SHARDS"/shard-* --out "$PTOLIFE_MERGED"
