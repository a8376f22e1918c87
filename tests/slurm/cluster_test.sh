#!/usr/bin/env bash
# The Slurm recipe of the README on a real Slurm: a private single-node cluster (munged,
# slurmctld, slurmd as child processes, their state in a temporary folder, a generated
# slurm.conf: no cgroups, proctrack/linuxproc, select/cons_tres, ports picked at random)
# runs bench/slurm/submit.sh on a small plan as a 4-shard array with the dependent merge:
#   1. the merged tables equal the unsharded run on every column but the times;
#   2. a shard cancelled while pending: the merge job is cancelled with it, and
#      `ocpbench merge --plan` refuses, naming the missing shard;
#   3. a stale shard (the same output written by an edited plan) is refused by merge and by the
#      resubmitted shard's --resume; once it is removed, `submit.sh --only 2` completes the set
#      and the tables equal the unsharded run again;
#   4. a shard requeued while running (scontrol requeue) finishes the solve under way, writes
#      its finished rows, restarts with --resume keeping them, appends to the same log, and the
#      merge equals the unsharded run.
# Stops exactly the daemons it started. Exit 77 (skipped, with the reason) where Slurm or
# munge is not installed or the test cannot run daemons (not root).
#
#   tests/slurm/cluster_test.sh OCPBENCH_BINARY
set -euo pipefail
ocpbench=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
started=$(date +%s)

for tool in munged slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool is not installed (scripts/setup.sh installs Slurm and munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: the private cluster's slurmd must run as root"; exit 77; }

dir=$(mktemp -d "${TMPDIR:-/tmp}/ocpbench_slurm.XXXXXX")
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ "${keep:-0}" = 1 ]; then echo "kept $dir"; else rm -rf "$dir"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$dir"/log/*.log; do echo "--- $log (last lines)"; tail -n 15 "$log"; done
  keep=1
  exit 1
}

# --- the cluster ------------------------------------------------------------------------------
mkdir -p "$dir"/{key,sock,state,spool,log}
chmod 700 "$dir/key"
chmod 755 "$dir/sock"
head -c 1024 /dev/urandom > "$dir/key/munge.key"
chmod 400 "$dir/key/munge.key"
munged --foreground --force --key-file="$dir/key/munge.key" --socket="$dir/sock/munge.socket" \
  --pid-file="$dir/sock/munged.pid" --seed-file="$dir/key/munged.seed" --log-file="$dir/log/munged.log" \
  >"$dir/log/munged.out" 2>&1 &
pids+=($!)

node=$(hostname -s)
port=$((20000 + RANDOM % 30000))
# cred_expire=10: a requeued job waits this long before it may start again (default 120 s).
cat >"$dir/slurm.conf" <<CONF
ClusterName=ocpbenchtest
SlurmctldHost=$node
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/sock/munge.socket,cred_expire=10
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=2
MinJobAge=600
NodeName=$node CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
for _ in $(seq 50); do [ -S "$dir/sock/munge.socket" ] && break; sleep 0.1; done
slurmctld -D -i -f "$SLURM_CONF" >"$dir/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$dir/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
  sleep 0.3
done
[ "$(sinfo -h -o %T 2>/dev/null)" = idle ] || fail "the node did not come up"
echo "cluster up: node $node, ports $port-$((port + 1)), in $(($(date +%s) - started)) s"

# A job's final state (waits until it has one).
state_of() {
  local s
  for _ in $(seq 600); do
    s=$(scontrol show job "$1" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n1 | cut -d= -f2)
    case "$s" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|PREEMPTED|DEADLINE) echo "$s"; return ;; esac
    sleep 0.5
  done
  echo "STILL-$s"
}
submit() {  # PLAN ARGS...: sets $shards and $merge, the two job ids
  local out
  out=$("$repo/bench/slurm/submit.sh" "$1" --ocpbench "$ocpbench" "${@:2}" 2>&1) || fail "submit.sh $*: $out"
  echo "$out"
  shards=$(echo "$out" | awk '/^shards:/ {print $3}')
  merge=$(echo "$out" | awk '/^merge:/ {print $3}')
}
same() {
  for t in tiny tiny_history tiny_trajectories; do
    /usr/bin/python3 "$repo/tests/slurm/same_tables.py" "$1/results/$t.csv" "$dir/reference/results/$t.csv" ||
      fail "$1/results/$t.csv differs from the unsharded run"
  done
}

# --- the plan, and its unsharded run --------------------------------------------------------
plan='name: slurm-test
repeats: 2
warmup: false
output: results/tiny.csv
history: results/tiny_history.csv
trajectories: results/tiny_trajectories.csv
runs:
  - task: lqr
    horizons: [10, 20]
    solvers: [ddp, ilqr, sqp]
  - task: pendulum
    horizon: 30
    solvers: [ilqr, ipopt-fixed-theta]'
mkdir -p "$dir"/{reference,run1,run2}
for d in reference run1 run2; do echo "$plan" >"$dir/$d/tiny.yaml"; done
(cd "$dir/reference" && "$ocpbench" plan tiny.yaml -q) || fail "the unsharded run"
[ "$("$ocpbench" plan "$dir/reference/tiny.yaml" --count)" = 8 ] || fail "plan --count is not 8"

# --- 1. four shards and the dependent merge -------------------------------------------------
cd "$dir/run1"
submit tiny.yaml --shards 4
[ "$(state_of "$merge")" = COMPLETED ] || fail "run 1: the merge job did not complete"
for k in 0 1 2 3; do [ "$(state_of "${shards}_$k")" = COMPLETED ] || fail "run 1: shard $k"; done
same "$dir/run1"
ls slurm-logs/ocpbench-shard-"${shards}"_{0,1,2,3}.log slurm-logs/ocpbench-merge-"$merge".log >/dev/null ||
  fail "run 1: a log is missing"
echo "1. four shards merged: equal to the unsharded run ($(($(date +%s) - started)) s)"

# --- 2. a shard cancelled while pending -----------------------------------------------------
cd "$dir/run2"
submit tiny.yaml --shards 4 -- --hold
scancel "${shards}_2"
scontrol release "$shards"
scontrol release "$merge"  # --hold went to both sbatch calls
for k in 0 1 3; do [ "$(state_of "${shards}_$k")" = COMPLETED ] || fail "run 2: shard $k"; done
[ "$(state_of "$merge")" = CANCELLED ] || fail "run 2: the merge ran although shard 2 was cancelled"
if message=$("$ocpbench" merge --plan tiny.yaml --shards 4 2>&1); then fail "run 2: merge accepted 3 of 4 shards"; fi
[[ "$message" == *"shard 2 of 4"*"results/tiny.shard2of4.csv' does not exist"* ]] || fail "run 2: merge said '$message'"
echo "2. shard 2 cancelled: merge job cancelled, merge refuses ($(($(date +%s) - started)) s): $message"

# --- 3. a stale shard, refused; removed, and the set completed ------------------------------
sed 's/^repeats: 2/repeats: 1/' tiny.yaml >edited.yaml
"$ocpbench" plan edited.yaml --shard 2/4 -q || fail "run 3: the edited plan's shard"
if message=$("$ocpbench" merge --plan tiny.yaml --shards 4 2>&1); then fail "run 3: merge accepted a stale shard"; fi
[[ "$message" == *"not of this plan"* ]] || fail "run 3: merge --plan said '$message'"
if message=$("$ocpbench" merge results/tiny.shard{0,1,2,3}of4.csv -o results/x.csv 2>&1); then
  fail "run 3: merge of the files accepted a stale shard"
fi
[[ "$message" == *"missing"* ]] || fail "run 3: merge said '$message'"
submit tiny.yaml --shards 4 --only 2
[ "$(state_of "${shards}_2")" = FAILED ] || fail "run 3: the resubmitted shard resumed from a stale file"
grep -q "holds rows of plan" slurm-logs/ocpbench-shard-"${shards}"_2.log || fail "run 3: the shard's log does not say why"
echo "   (resubmitted shard failed: $(($(date +%s) - started)) s)"
[ "$(state_of "$merge")" = CANCELLED ] || fail "run 3: the merge ran after a failed shard"
rm results/tiny.shard2of4*.csv results/tiny_history.shard2of4.csv results/tiny_trajectories.shard2of4.csv
submit tiny.yaml --shards 4 --only 2
[ "$(state_of "$merge")" = COMPLETED ] || fail "run 3: the merge after resubmitting shard 2"
same "$dir/run2"
echo "3. stale shard refused by merge and --resume; resubmitted: equal to the unsharded run ($(($(date +%s) - started)) s)"
# --- 4. a shard requeued while running keeps its finished cases and its log ----------------
mkdir -p "$dir/run3" "$dir/reference3"
slow='name: slurm-requeue
repeats: 2
warmup: false
output: results/slow.csv
runs:
  - task: cartpole
    horizons: [100, 150, 300, 350]
    solvers: [ipopt-fixed-theta]'
echo "$slow" >"$dir/run3/slow.yaml"
echo "$slow" >"$dir/reference3/slow.yaml"
cd "$dir/run3"
submit slow.yaml --shards 2
log="slurm-logs/ocpbench-shard-${shards}_0.log"
for _ in $(seq 600); do grep -q "^\[1/2\].*repeat 2/2" "$log" 2>/dev/null && break; sleep 0.1; done
grep -q "^\[1/2\].*repeat 2/2" "$log" || fail "run 4: shard 0 did not finish its first case"
scontrol requeue "${shards}_0"
[ "$(state_of "$merge")" = COMPLETED ] || fail "run 4: the merge after the requeue"
grep -q "restart 0" "$log" && grep -q "restart 1" "$log" || fail "run 4: the log does not hold both runs of shard 0"
grep -q "resume: [1-9][0-9]* rows of results/slow.shard0of2.csv kept" "$log" || fail "run 4: the requeued shard did not resume"
(cd "$dir/reference3" && "$ocpbench" plan slow.yaml -q) || fail "run 4: the unsharded run"
/usr/bin/python3 "$repo/tests/slurm/same_tables.py" results/slow.csv "$dir/reference3/results/slow.csv" ||
  fail "run 4: the merge differs from the unsharded run"
echo "4. shard 0 requeued while running: resumed ($(grep -o "resume: [0-9]* rows" "$log")), log kept, merge equal ($(($(date +%s) - started)) s)"
echo "slurm test passed in $(($(date +%s) - started)) s"
