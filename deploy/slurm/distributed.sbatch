#!/usr/bin/env bash
# One distributed training run over a Slurm allocation: the learner on the allocation's first
# node and ACTORS_PER_NODE actors on every node (the first one too: a one-node allocation runs
# the whole run there). The DDS peers come from Slurm's node list (scontrol show hostnames); the
# DDS Security material is made once, here, in the run directory, which every node reads (it is
# on shared storage, as the run is). srun starts the learner and one actors.sh per node; the
# learner ends the run and the actors exit with it; scancel stops them all (srun forwards it).
# Submitted by deploy/slurm/distributed.sh, which sets COPO_ROOT, CONFIG, RUN_DIR, STEPS,
# ACTORS_PER_NODE and INSECURE.
#SBATCH --job-name=copo-distributed
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --open-mode=append
set -uo pipefail
ROOT="${COPO_ROOT:?COPO_ROOT: the repository (deploy/slurm/distributed.sh sets it)}"
CONFIG="${CONFIG:?CONFIG: the experiment file}" RUN_DIR="${RUN_DIR:?RUN_DIR: the run directory}"
PER_NODE="${ACTORS_PER_NODE:-1}" RUN_ID="slurm-$SLURM_JOB_ID"
mapfile -t nodes < <(scontrol show hostnames "$SLURM_JOB_NODELIST")
[ "${#nodes[@]}" -ge 1 ] || { echo "distributed.sbatch: no nodes in SLURM_JOB_NODELIST" >&2; exit 2; }
ip_of() {
  local ip
  ip="$(getent ahostsv4 "$1" | awk 'NR == 1 { print $1 }')"
  [ -n "$ip" ] || { echo "distributed.sbatch: node $1 has no IPv4 address" >&2; exit 2; }
  echo "$ip"
}
learner_ip="$(ip_of "${nodes[0]}")"
actor_ips=""
for n in "${nodes[@]}"; do actor_ips="${actor_ips:+$actor_ips,}$(ip_of "$n")"; done
mkdir -p "$RUN_DIR"
SECURITY=(--insecure)
if [ "${INSECURE:-0}" -ne 1 ]; then
  # Made once for the whole run, before any process starts (secure_default makes it when missing).
  source "$ROOT/deploy/secure_default.sh"
  secure_default distributed.sbatch 0 "$RUN_DIR/security" 1 0
  SECURITY=(--secure "$RUN_DIR/security")
fi
echo "job $SLURM_JOB_ID: run $RUN_ID, learner on ${nodes[0]} ($learner_ip), $PER_NODE actor(s) on each of ${#nodes[@]} node(s): ${nodes[*]}"
# --overlap: the learner's step and the actors' share the allocation's CPUs on the first node.
srun --overlap --nodes=1 --ntasks=1 --nodelist="${nodes[0]}" \
  bash "$ROOT/deploy/learner.sh" --config "$CONFIG" --run-id "$RUN_ID" --run-dir "$RUN_DIR" \
  "${SECURITY[@]}" --peers "$actor_ips" ${STEPS:+--steps "$STEPS"} &
learner=$!
# One actors.sh per node; ids unique across nodes from the node's index in the allocation.
srun --overlap --nodes="${#nodes[@]}" --ntasks="${#nodes[@]}" --ntasks-per-node=1 \
  bash -c 'exec bash "$0/deploy/actors.sh" --config "$1" --run-id "$2" --count "$3" \
    --first-id $((SLURM_NODEID * $3)) --log-dir "$4/actors_$SLURMD_NODENAME" "${@:5}"' \
  "$ROOT" "$CONFIG" "$RUN_ID" "$PER_NODE" "$RUN_DIR" "${SECURITY[@]}" --peers "$learner_ip" &
actors=$!
wait "$learner"; rc=$?
echo "job $SLURM_JOB_ID: the learner exited with $rc"
# The actors leave when the learner ends the run; give them a minute, then stop them.
for _ in $(seq 1 60); do kill -0 "$actors" 2> /dev/null || break; sleep 1; done
kill -TERM "$actors" 2> /dev/null
wait "$actors"
exit "$rc"
