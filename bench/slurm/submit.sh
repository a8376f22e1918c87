#!/usr/bin/env bash
# Submits a plan to Slurm as an array of N shards and a merge job that depends on them:
#
#   bench/slurm/submit.sh PLAN --shards N [--only K,K,...] [--ocpbench PATH] [-- SBATCH-OPTION ...]
#
# Run it from the folder the plan's relative outputs should land in (the jobs start there);
# logs go to slurm-logs/. Prints the two job ids. N may not exceed the plan's number of cases
# (`ocpbench plan PLAN --count`). Shards resume: a shard file already in the folder with rows of
# the same plan and shard keeps them, so `--only K` re-runs just the cases shard K lacks (after
# a cancellation or a failure), followed by a new merge. Options after `--` go to both sbatch
# calls (e.g. --partition=..., --time=..., --hold).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage() { echo "usage: $0 PLAN --shards N [--only K,K,...] [--ocpbench PATH] [-- SBATCH-OPTION ...]" >&2; exit 2; }

[ $# -ge 1 ] || usage
plan=$1; shift
shards=""; only=""; ocpbench="${OCPBENCH:-$here/../../build/bench/ocpbench}"; extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=${2:-}; shift 2 ;;
    --only) only=${2:-}; shift 2 ;;
    --ocpbench) ocpbench=${2:-}; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "submit.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
[ -f "$plan" ] || { echo "submit.sh: no plan file '$plan'" >&2; exit 2; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards N (a positive integer) is required" >&2; exit 2; }
[ -x "$ocpbench" ] || { echo "submit.sh: no ocpbench binary at '$ocpbench' (build it, or --ocpbench PATH)" >&2; exit 2; }
ocpbench=$(cd "$(dirname "$ocpbench")" && pwd)/$(basename "$ocpbench")

cases=$("$ocpbench" plan "$plan" --count)
if [ "$shards" -gt "$cases" ]; then
  echo "submit.sh: $plan has $cases case(s); use at most $cases shards" >&2
  exit 2
fi
array="0-$((shards - 1))"
if [ -n "$only" ]; then
  [[ "$only" =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "submit.sh: --only takes K,K,... (shard indices)" >&2; exit 2; }
  for k in ${only//,/ }; do
    [ "$k" -lt "$shards" ] || { echo "submit.sh: --only $k: shards are 0 to $((shards - 1))" >&2; exit 2; }
  done
  array=$only
fi
mkdir -p slurm-logs
export OCPBENCH="$ocpbench"
shards_job=$(sbatch --parsable --export=ALL --array="$array" "${extra[@]}" "$here/shard.sbatch" "$plan" "$shards")
shards_job=${shards_job%%;*}  # --parsable prints "id[;cluster]"
merge_job=$(sbatch --parsable --export=ALL --dependency=afterok:"$shards_job" --kill-on-invalid-dep=yes \
  "${extra[@]}" "$here/merge.sbatch" "$plan" "$shards")
merge_job=${merge_job%%;*}
echo "shards: job $shards_job (array $array of $shards; $cases cases)"
echo "merge:  job $merge_job (after every shard succeeds)"
