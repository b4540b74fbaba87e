#!/bin/sh
# End-to-end on a one-node Slurm cluster (`make test-cluster`, run by
# .ci/run): munged, slurmctld and slurmd from Debian's munge and slurm-wlm,
# started here with a key, a configuration and state in a temporary
# directory; contrib/slurm/sweep.sbatch submitted as a 0-based array job;
# its shards merged and compared byte for byte with the one-machine sweep.
#
# Every daemon is started by this script and stopped on every way out
# (normal end, failure, signal); every wait is bounded. Needs root (slurmd
# runs jobs as the submitting user and manages their processes).
set -u
EVADYN=${EVADYN:-$(pwd)/evadyn}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
fails=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fails=$((fails + 1)); }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }

for c in munged munge slurmctld slurmd sbatch squeue sinfo scontrol; do
    if ! command -v "$c" >/dev/null 2>&1; then
        echo "e2e_slurm: $c is not installed (Debian packages slurm-wlm and munge)"
        [ "${CI:-}" = true ] && { echo "0 passed, 1 failed"; exit 1; }
        echo "skip: no Slurm here"; exit 0
    fi
done
if [ "$(id -u)" -ne 0 ]; then
    echo "e2e_slurm: needs root to run slurmd"
    [ "${CI:-}" = true ] && { echo "0 passed, 1 failed"; exit 1; }
    echo "skip: not root"; exit 0
fi

tmp=$(mktemp -d /tmp/evadyn-slurm.XXXXXX)
chmod 755 "$tmp"
pids=""
job=""
# Cancel the job (its tasks end before slurmd does), stop what was started
# (slurmd, slurmctld, then munged), politely then firmly, and remove the
# directory; on every exit path.
cleanup() {
    trap - EXIT INT TERM HUP
    if [ -n "$job" ]; then
        # shellcheck disable=SC2086
        scancel $job 2>/dev/null
        i=0
        while [ -n "$(squeue -h -j "$(echo $job | tr ' ' ,)" 2>/dev/null)" ] && [ $i -lt 50 ]; do
            sleep 0.2; i=$((i + 1))
        done
    fi
    for p in $pids; do kill "$p" 2>/dev/null; done
    for p in $pids; do
        i=0
        while kill -0 "$p" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
        kill -9 "$p" 2>/dev/null
    done
    rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
# wait_for SECONDS COMMAND: poll until COMMAND succeeds; 1 on time out.
wait_for() {
    n=$(($1 * 5)); shift
    while [ "$n" -gt 0 ]; do
        if eval "$1" >/dev/null 2>&1; then return 0; fi
        sleep 0.2; n=$((n - 1))
    done
    return 1
}
fail_with_logs() {
    bad "$1"
    for f in "$tmp"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 30 "$f"; }; done
    echo "e2e_slurm: $fails failed"; echo "0 passed, $fails failed"
    exit 1
}

# --- munge: its own key and socket
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$tmp/munge.key"
munged -F -f --socket="$tmp/munge.sock" --key-file="$tmp/munge.key" --pid-file="$tmp/munged.pid" \
    --seed-file="$tmp/munged.seed" --log-file="$tmp/munged.log" >"$tmp/munged.out.log" 2>&1 &
pids="$! $pids"
wait_for 10 "munge -S '$tmp/munge.sock' -n | unmunge -S '$tmp/munge.sock'" || fail_with_logs "munged starts"
ok "munged starts"

# --- Slurm: one node of 2 CPUs on 127.0.0.1, ports picked from this process
node=$(hostname -s)
port=$((20000 + $$ % 20000))
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/work"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=evadyntest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=evadyn Nodes=$node Default=YES MaxTime=10 State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out.log" 2>&1 &
pids="$! $pids"
wait_for 20 "scontrol ping | grep -q UP" || fail_with_logs "slurmctld starts"
ok "slurmctld starts"
slurmd -D -f "$SLURM_CONF" -N "$node" >"$tmp/slurmd.out.log" 2>&1 &
pids="$! $pids"
wait_for 30 "sinfo -h -N -o %t | grep -Eq '^(idle|mix|alloc)'" || fail_with_logs "slurmd registers, the node is idle"
ok "slurmd registers, the node is idle"

# --- the sweep as a 0-based array of 4 tasks, one CPU each
scn=$root/presets/sts63-fixed.eva
args="--vary trajectory.radius=0.02:0.2:10 --vary trajectory.period=5:20:4"
cd "$tmp/work" || fail_with_logs "work directory"
# shellcheck disable=SC2086
"$EVADYN" sweep "$scn" $args --csv one.csv --gnuplot sweep.gp >one.txt 2>&1
mv sweep.gp one.gp
start=$(date +%s)
# a 0-based array of 4 tasks and a 1-based one of 3, submitted together
job=$(SWEEP_SCENARIO=$scn SWEEP_ARGS=$args SWEEP_DIR=parts EVADYN=$EVADYN \
    sbatch --parsable --array=0-3 --cpus-per-task=1 --output="$tmp/task-%a.log" \
    "$root/contrib/slurm/sweep.sbatch" 2>"$tmp/sbatch.log")
job1=$(SWEEP_SCENARIO=$scn SWEEP_ARGS=$args SWEEP_DIR=parts1 EVADYN=$EVADYN \
    sbatch --parsable --array=1-3 --cpus-per-task=1 --output="$tmp/task1-%a.log" \
    "$root/contrib/slurm/sweep.sbatch" 2>>"$tmp/sbatch.log")
check "sbatch accepts the array jobs" "[ -n '$job' ] && [ -n '$job1' ]"
[ -n "$job" ] && [ -n "$job1" ] || fail_with_logs "sbatch"
job="$job $job1" # cleanup cancels both
jobs_csv=$(echo "$job" | tr ' ' ,)
wait_for 90 "[ -z \"\$(squeue -h -j '$jobs_csv' 2>/dev/null)\" ]" || fail_with_logs "the array jobs end within 90 s"
ok "the array jobs end ($(($(date +%s) - start)) s)"
check "every task exited 0" \
    "[ \$(for j in $job; do scontrol show job \$j; done 2>/dev/null | grep -c 'ExitCode=0:0') -eq 7 ]"
check "four shard CSVs, parts/part-0..3.csv" "[ \$(ls parts/part-*.csv 2>/dev/null | wc -l) -eq 4 ]"
check "0-based: task 0 ran shard 1/4, task 3 shard 4/4" \
    "head -n 1 parts/part-0.csv | grep -q 'shard 1/4' && head -n 1 parts/part-3.csv | grep -q 'shard 4/4'"
check "1-based: task 1 ran shard 1/3, task 3 shard 3/3" \
    "head -n 1 parts1/part-1.csv | grep -q 'shard 1/3' && head -n 1 parts1/part-3.csv | grep -q 'shard 3/3'"
check "each task used the one CPU Slurm gave it" \
    "[ \$(grep -l '^# jobs: 1\$' parts/part-*.csv parts1/part-*.csv | wc -l) -eq 7 ]"
"$EVADYN" sweep merge parts/part-3.csv parts/part-1.csv parts/part-0.csv parts/part-2.csv \
    --csv merged.csv --gnuplot sweep.gp >merged.txt 2>"$tmp/merge.log"
check "merge: exit 0" "[ \$? -eq 0 ]"
check "merge: the CSV equals the one-machine sweep's byte for byte" "cmp -s one.csv merged.csv"
check "merge: the gnuplot map too" "cmp -s one.gp sweep.gp"
check "merge: the report after its first line too" "[ \"\$(sed 1d one.txt)\" = \"\$(sed 1d merged.txt)\" ]"
"$EVADYN" sweep merge parts1/part-2.csv parts1/part-3.csv parts1/part-1.csv --csv merged1.csv \
    >/dev/null 2>>"$tmp/merge.log"
check "merge of the 1-based array: the same CSV" "cmp -s one.csv merged1.csv"
cd "$root" || true

echo "e2e_slurm: $fails failed"
[ "$fails" -eq 0 ] && echo "cluster: 1 passed, 0 failed" || echo "cluster: 0 passed, 1 failed"
[ "$fails" -eq 0 ]
