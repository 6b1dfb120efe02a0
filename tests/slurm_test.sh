#!/usr/bin/env bash
# Slurm for real (ctest slurm): starts munged, slurmctld and slurmd on this machine with a
# generated slurm.conf (one node, 2 CPUs) in a private directory, submits a grid of 4 tiny runs
# as a job array with deploy/slurm/submit.sh, and checks that all 4 finish and that the dependent
# collect job lists them; then submits one longer run, requeues it mid-run (scontrol requeue),
# and checks that it resumed from its checkpoint (the log line, and env steps that go on rather
# than start again); then runs one distributed training job (a learner and 2 actors, secured)
# with deploy/slurm/distributed.sh. Stops the daemons at the end. Skipped (77) when not root or when Debian's
# slurm-wlm and munge are not installed (deploy/bootstrap.sh installs them).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for b in munged slurmctld slurmd sbatch scontrol squeue; do
  command -v "$b" > /dev/null || { echo "slurm_test: SKIPPED: $b not installed (apt install slurm-wlm munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "slurm_test: SKIPPED: needs root to run slurmctld and slurmd"; exit 77; }
D="$(mktemp -d /tmp/copo_slurm.XXXXXX)"
fail() { echo "slurm_test: FAIL: $*"; for f in "$D"/log/*.log "$D"/runs*/slurm/*.log; do [ -f "$f" ] && { echo "== $f"; tail -20 "$f"; }; done; exit 1; }
cleanup() {
  [ -f "$D/run/slurmd.pid" ] && kill "$(cat "$D/run/slurmd.pid")" 2> /dev/null
  [ -f "$D/run/slurmctld.pid" ] && kill "$(cat "$D/run/slurmctld.pid")" 2> /dev/null
  [ -f "$D/munge/pid" ] && kill "$(cat "$D/munge/pid")" 2> /dev/null
  sleep 1
  rm -rf "$D"
}
trap cleanup EXIT
mkdir -p "$D/munge" "$D/state" "$D/spool" "$D/log" "$D/run"
head -c 1024 /dev/urandom > "$D/munge/munge.key" && chmod 400 "$D/munge/munge.key"
munged --force -S "$D/munge/socket" --key-file="$D/munge/munge.key" --pid-file="$D/munge/pid" \
  --log-file="$D/munge/log" --seed-file="$D/munge/seed" || fail "munged did not start"
host="$(hostname)" port=$((20000 + $$ % 20000))
cat > "$D/slurm.conf" <<CONF
ClusterName=copotest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$D/munge/socket
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$D/log/jobcomp.txt
MpiDefault=none
ReturnToService=2
KillWait=30
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$D/slurm.conf"
t0=$(date +%s)
slurmctld -c || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
for _ in $(seq 1 30); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %T | grep -q idle || fail "the node did not come up idle"
echo "slurm_test: controller and node up in $(($(date +%s) - t0)) s"

# 1. A grid of 4 tiny runs as an array, and the collect job after it.
ids="$(bash "$ROOT/deploy/slurm/submit.sh" --scenes intersection --algos "copo ipo" --seeds "0 1" \
  --steps 1600 --out "$D/runs" -- --time=00:10:00)" || fail "submit.sh failed"
collect="${ids#* }"
for _ in $(seq 1 240); do
  [ -n "$(squeue -h -j "$collect" 2> /dev/null)" ] || break
  sleep 1
done
grep -q "^4 of 4 finished" "$D/runs/slurm/summary.txt" 2> /dev/null || fail "the array's 4 runs did not all finish"
for r in intersection_copo_s0 intersection_ipo_s0 intersection_copo_s1 intersection_ipo_s1; do
  grep -q "^$r finished 1600" "$D/runs/slurm/summary.txt" || fail "$r is not listed finished at 1600 env steps"
done
echo "slurm_test: array of 4 finished and collected in $(($(date +%s) - t0)) s"

# 2. One longer run, requeued mid-run: it must resume from its checkpoint.
ids="$(bash "$ROOT/deploy/slurm/submit.sh" --scenes intersection --algos copo --seeds 7 \
  --steps 16000 --out "$D/runs_rq" -- --time=00:10:00)" || fail "submit.sh failed"
array="${ids% *}" collect="${ids#* }"
run="$D/runs_rq/intersection_copo_s7"
for _ in $(seq 1 120); do
  [ "$(tail -n +2 "$run/progress.csv" 2> /dev/null | wc -l)" -ge 2 ] && break
  sleep 1
done
before="$(tail -1 "$run/progress.csv" | cut -d, -f2)"
[ -n "$before" ] || fail "the run did not start"
scontrol requeue "${array}_0" || fail "scontrol requeue failed"
for _ in $(seq 1 400); do
  [ -n "$(squeue -h -j "$collect" 2> /dev/null)" ] || break
  sleep 1
done
log="$(cat "$D"/runs_rq/slurm/task_*.log)"
grep -q "restart 1" <<< "$log" || fail "the task was not started again after the requeue"
resumed="$(grep -o "resumed from .* at iteration [0-9]*, [0-9]* env steps" <<< "$log" | head -1)"
[ -n "$resumed" ] || fail "the requeued run did not resume from its checkpoint"
[ -f "$run/done" ] || fail "the requeued run did not finish"
# The env steps go on: no row after the resume starts again below the checkpoint's.
steps="$(tail -n +2 "$run/progress.csv" | cut -d, -f2 | tr '\n' ' ')"
python3 -c "import sys; s=[int(x) for x in sys.argv[1].split()]; sys.exit(0 if s == sorted(s) and len(s) == len(set(s)) and s[-1] == 16000 else 1)" "$steps" \
  || fail "progress.csv env steps are not one run going on: $steps"
echo "slurm_test: requeued at $before env steps, $resumed, finished at 16000 in $(($(date +%s) - t0)) s"

# 3. One distributed run through sbatch: the learner and 2 actors (one node here), the peers from
#    Slurm's node list, DDS Security material made by the job in the run directory.
drun="$D/runs_dist"
job="$(bash "$ROOT/deploy/slurm/distributed.sh" --config "$ROOT/deploy/configs/intersection_copo.pbtxt" \
  --nodes 1 --actors-per-node 2 --steps 3200 --run-dir "$drun" -- --time=00:10:00)" \
  || fail "distributed.sh failed"
for _ in $(seq 1 300); do
  [ -n "$(squeue -h -j "$job" 2> /dev/null)" ] || break
  sleep 1
done
[ -z "$(squeue -h -j "$job" 2> /dev/null)" ] || { scancel "$job"; fail "the distributed job did not end in 300 s"; }
grep -q "the learner exited with 0" "$drun/job_$job.log" 2> /dev/null || { tail -20 "$drun/job_$job.log" "$drun/learner.log"; fail "the distributed job's learner did not exit cleanly"; }
[ -f "$drun/security/ca_cert.pem" ] || fail "the job made no DDS Security material in its run directory"
last="$(tail -1 "$drun/progress.csv" 2> /dev/null | cut -d, -f2)"
[ "${last:-0}" -ge 3200 ] || fail "the distributed run stopped at ${last:-0} env steps, not 3200"
actor_logs="$(ls "$drun"/actors_*/ 2> /dev/null | grep -c .)"
[ "$actor_logs" -ge 2 ] || fail "the distributed run has $actor_logs actor logs, not 2"
echo "slurm_test: distributed job (learner + 2 actors, secured) trained $last env steps in $(($(date +%s) - t0)) s"
echo "slurm_test: PASS"
