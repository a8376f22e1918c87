#!/bin/bash
# One shard of a plan: array task K of N runs `ocpbench plan PLAN --shard K/N --resume`.
# Submitted by bench/slurm/submit.sh, which sets OCPBENCH (the binary) and creates slurm-logs/.
#
# --requeue: a preempted or failed node's task is run again, and --resume keeps the cases it
# had finished (its rows carry the plan's hash and this shard, so nothing stale is kept).
# --open-mode=append: the log of a requeued task continues instead of starting over.
#SBATCH --job-name=ocpbench-shard
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=slurm-logs/%x-%A_%a.log
#SBATCH --cpus-per-task=1
set -euo pipefail
plan=$1
shards=$2
echo "== $(date -u +%FT%TZ) shard ${SLURM_ARRAY_TASK_ID}/${shards} of ${plan} on $(hostname)," \
     "job ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}, restart ${SLURM_RESTART_COUNT:-0}"
exec "${OCPBENCH:?set by submit.sh}" plan "$plan" --shard "${SLURM_ARRAY_TASK_ID}/${shards}" --resume
