#!/usr/bin/env bash
# docs/jobs/slurm-array.sh on a real scheduler. The test starts a single-node Slurm of its own
# on 127.0.0.1 (slurmctld, slurmd and munged with their own slurm.conf, munge key and socket,
# free ports, state, spool and logs, all under one temporary folder; nothing of the machine's
# is read or changed) and stops it on exit, failure included. `sbatch --array=1-4 --wait` runs
# the script over a folder of inputs, exactly as the script's usage lines say; then every input
# must be converted exactly once: the four reports are all non-empty, together list every input
# once with status ok and nothing else, and the outputs equal a single-process conversion of
# the same list byte for byte.
#   slurm_array_test.sh CURVIFY REPO
# Skipped (exit 77, with the reason) without the packages (scripts/setup.sh installs slurm-wlm
# and munge) or without root (slurmd starts jobs as their user); where both are there, a
# scheduler that does not start is a failure, with its logs.
set -uo pipefail
export LC_ALL=C
curvify=$(realpath "$1")
repo=$(realpath "$2")
job_script=$repo/docs/jobs/slurm-array.sh
skip() {
  echo "SKIP: $*"
  exit 77
}

PATH=$(dirname "$curvify"):$PATH:/usr/sbin:/sbin
command -v jq >/dev/null || skip "no jq (scripts/setup.sh installs it)"
for tool in munged munge unmunge slurmctld slurmd sbatch sinfo squeue scancel; do
  command -v "$tool" >/dev/null || skip "no $tool (scripts/setup.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start jobs; run the test as root"
# A cluster the test may itself run inside must not leak in: these variables steer the clients.
for name in $(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SRUN|SQUEUE|SINFO|SCANCEL)_'); do
  unset "$name"
done

work=$(mktemp -d "${TMPDIR:-/tmp}/curvify-slurm.XXXXXX") || exit 1
chmod 755 "$work" # munged wants its socket's folders searchable by all
# Every process of this cluster (daemons, job steps, the jobs' curvify) carries this marker in
# its environment, so that cleanup finds what is left even when the daemons are gone.
marker="CURVIFY_SLURM_TEST=$work"
munged_pid='' slurmctld_pid='' slurmd_pid='' sbatch_pid=''
# Whether process PID is one of this cluster's (an ended one's number may have been reused).
ours() { grep -qzxF "$marker" "/proc/$1/environ" 2>/dev/null; }
cleanup() {
  trap '' INT TERM
  local pids=() pid p alive left
  for pid in "$munged_pid" "$slurmctld_pid" "$slurmd_pid"; do [ -z "$pid" ] || pids+=("$pid"); done
  [ -n "$sbatch_pid" ] && ours "$sbatch_pid" && kill -TERM "$sbatch_pid"
  if [ -n "$slurmctld_pid" ] && ours "$slurmctld_pid"; then
    # Every job of this private cluster is the test's.
    scancel --quiet --user="$(id -un)" 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  for pid in "${pids[@]}"; do ours "$pid" && kill -TERM "$pid"; done
  for _ in $(seq 50); do
    alive=0
    for pid in "${pids[@]}"; do ours "$pid" && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for _ in $(seq 20); do
    left=$(grep -lzxF "$marker" /proc/[0-9]*/environ 2>/dev/null) # exit 2: unreadable ones
    [ -n "$left" ] || break
    for p in $left; do
      p=${p#/proc/}
      kill -KILL "${p%/environ}" 2>/dev/null
    done
    sleep 0.1
  done
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
show_logs() {
  local log
  for log in "$work"/log/* "$work"/job/logs/*; do
    [ -f "$log" ] || continue
    echo "--- ${log#"$work"/} (last 20 lines)"
    tail -n 20 "$log"
  done
}
fail() {
  echo "FAIL: $*"
  show_logs
  exit 1
}

# Two free ports below the usual ephemeral range (32768-60999): none of the machine's sockets,
# in any state, holds them.
used=" $(for f in /proc/net/tcp /proc/net/tcp6; do
  [ -r "$f" ] && tail -n +2 "$f" | while read -r _ local _; do echo $((16#${local##*:})); done
done | sort -u | tr '\n' ' ') "
for _ in $(seq 100); do
  port=$((20000 + RANDOM % 12000))
  [[ $used == *" $port "* || $used == *" $((port + 1)) "* ]] || break
done

mkdir -p "$work"/{munge,state,spool,log,job/logs,in/a,in/b,in/samples}
chmod 755 "$work/munge"
dd if=/dev/urandom of="$work/munge/key" bs=1024 count=1 status=none
chmod 400 "$work/munge/key"
socket=$work/munge/socket
host=$(hostname -s 2>/dev/null || uname -n)
cat >"$work/slurm.conf" <<EOF
ClusterName=curvifytest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
MailProg=/bin/true
# no cgroups, no accounting: only what a batch job array needs
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
# sbatch --wait polls every 2 s while MinJobAge/2 allows no more (its sleep grows x4 otherwise)
MinJobAge=4
# The node declares room for four of the script's tasks at once (4 CPUs, 8G each) whatever the
# machine has: the script runs with its own #SBATCH lines, unchanged.
SlurmdParameters=config_overrides
NodeName=curvify-node NodeHostname=$host NodeAddr=127.0.0.1 CPUs=16 RealMemory=32768 State=UNKNOWN
PartitionName=curvify Nodes=curvify-node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf

env "$marker" munged --foreground --key-file="$work/munge/key" --socket="$socket" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed" \
  --log-file="$work/log/munged.log" >"$work/log/munged.out" 2>&1 &
munged_pid=$!
for _ in $(seq 50); do
  munge -n -S "$socket" 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1 && break
  kill -0 "$munged_pid" 2>/dev/null || fail "munged did not start"
  sleep 0.1
done
munge -n -S "$socket" | unmunge -S "$socket" >/dev/null || fail "munged does not answer on $socket"

env "$marker" slurmctld -D -i >"$work/log/slurmctld.out" 2>&1 &
slurmctld_pid=$!
env "$marker" slurmd -D -N curvify-node >"$work/log/slurmd.out" 2>&1 &
slurmd_pid=$!
state=
for _ in $(seq 100); do
  state=$(sinfo -h -n curvify-node -o %T 2>/dev/null)
  [ "$state" = idle ] && break
  kill -0 "$slurmctld_pid" 2>/dev/null || fail "slurmctld did not start"
  kill -0 "$slurmd_pid" 2>/dev/null || fail "slurmd did not start"
  sleep 0.1
done
[ "$state" = idle ] || fail "the node is '${state:-unknown}', not idle, 10 s after start"

# The inputs: the bundled samples, generated OBJ files in two folders, one with a space in its
# name. 15 inputs over 4 shards: every task has some.
cp "$repo"/samples/*.glb "$work/in/samples/" || fail "no samples in $repo/samples"
for i in 1 2 3 4 5; do
  printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$work/in/a/tri$i.obj"
  printf 'v 0 0 0\nv %d 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n' "$i" >"$work/in/b/pair$i.obj"
done
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$work/in/b/with space.obj"
find "$work/in" -type f | sort >"$work/inputs.txt"
count=$(wc -l <"$work/inputs.txt")

cd "$work/job" || fail "no job folder"
# In the background, so that a signal to the test is handled at once, not after sbatch.
env "$marker" timeout 120 sbatch --array=1-4 --wait "$job_script" \
  "$work/inputs.txt" "$work/converted" "$work/reports" >"$work/sbatch.out" 2>&1 &
sbatch_pid=$!
wait "$sbatch_pid"
rc=$?
sbatch_pid=''
job=$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' "$work/sbatch.out")
[ -n "$job" ] || fail "sbatch did not submit the array: $(cat "$work/sbatch.out")"
[ "$rc" -eq 0 ] || fail "sbatch --array=1-4 --wait exited $rc (124: not done in 120 s)"

for k in 1 2 3 4; do
  [ -f "logs/curvify-$job-$k.out" ] || fail "task $k left no log logs/curvify-$job-$k.out"
  report=$work/reports/report-$k.json
  jq -e '(.files | length) > 0 and .ok == (.files | length) and .failed == 0' "$report" >/dev/null ||
    fail "task $k's report is missing, empty or not all ok: $(cat "$report" 2>&1)"
done
reported=$(jq -r '.files[].input' "$work"/reports/report-*.json | sort)
twice=$(uniq -d <<<"$reported")
[ -z "$twice" ] || fail "converted more than once: $twice"
missing=$(comm -23 "$work/inputs.txt" <(echo "$reported"))
[ -z "$missing" ] || fail "in no report: $missing"
extra=$(comm -13 "$work/inputs.txt" <(echo "$reported"))
[ -z "$extra" ] || fail "reported but not an input: $extra"
not_ok=$(jq -r '.files[] | select(.status != "ok") | "\(.input): \(.status) \(.error)"' \
  "$work"/reports/report-*.json)
[ -z "$not_ok" ] || fail "not converted: $not_ok"
outputs=$(cd "$work/converted" && find . -type f | wc -l)
[ "$outputs" -eq "$count" ] || fail "$outputs files in the output folder for $count inputs"

# The same list in one process gives the same files, byte for byte.
curvify --inputs-from "$work/inputs.txt" -o "$work/single" --geometry hyperbolic --quiet ||
  fail "the single-process conversion failed"
diff -r "$work/single" "$work/converted" >/dev/null ||
  fail "the array's outputs differ from one process's: $(diff -rq "$work/single" "$work/converted")"
echo "docs/jobs/slurm-array.sh: sbatch --array=1-4 converted each of $count inputs exactly once" \
  "(job $job on a private single-node Slurm, ports $port-$((port + 1)))"
