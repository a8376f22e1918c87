#!/bin/bash
# The merge of a plan's N shards, submitted by bench/slurm/submit.sh with
# --dependency=afterok:<the shards' array job>, so it runs once every shard has succeeded (and
# is cancelled, --kill-on-invalid-dep, if one fails). `ocpbench merge --plan` refuses a missing,
# partial or stale shard by name, so a table it writes is complete.
#SBATCH --job-name=ocpbench-merge
#SBATCH --open-mode=append
#SBATCH --output=slurm-logs/%x-%j.log
#SBATCH --cpus-per-task=1
set -euo pipefail
echo "== $(date -u +%FT%TZ) merge of $2 shards of $1 on $(hostname), job ${SLURM_JOB_ID}"
exec "${OCPBENCH:?set by submit.sh}" merge --plan "$1" --shards "$2"
