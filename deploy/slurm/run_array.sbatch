#!/usr/bin/env bash
# One run of a grid per array task: line SLURM_ARRAY_TASK_ID + 1 of GRID ("scene algo seed"),
# trained by deploy/campaign/sweep.sh into OUT (resumable: a requeued task continues from the run's
# checkpoint). Before a time limit or on preemption Slurm signals the batch shell (--signal
# below); it stops the run (copo_train writes its checkpoint on SIGTERM) and requeues the task.
# Submitted by deploy/slurm/submit.sh, which sets GRID, OUT, STEPS, COLLECT and COPO_ROOT.
#SBATCH --job-name=copo-run
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --signal=B:USR1@120
set -uo pipefail
ROOT="${COPO_ROOT:?COPO_ROOT: the repository (deploy/slurm/submit.sh sets it)}"
line="$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "${GRID:?GRID: the grid file}")"
read -r scene algo seed <<< "$line"
[ -n "${seed:-}" ] || { echo "run_array.sbatch: no line $((SLURM_ARRAY_TASK_ID + 1)) in $GRID" >&2; exit 2; }
echo "task $SLURM_ARRAY_TASK_ID (job $SLURM_JOB_ID, restart ${SLURM_RESTART_COUNT:-0}): $scene $algo seed $seed on $(hostname)"
args=(--scenes "$scene" --algos "$algo" --seeds "$seed" --out "${OUT:?OUT}" ${STEPS:+--steps "$STEPS"})
[ -z "${COLLECT:-}" ] || args+=(--collect "$COLLECT")
[ -z "${SNAPSHOT:-}" ] || args+=(--snapshot-every "$SNAPSHOT")
export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
requeue=0
stop() {
  requeue=1
  echo "task $SLURM_ARRAY_TASK_ID: signalled, checkpointing and requeueing"
  [ -n "${child:-}" ] && kill -TERM -- "-$child" 2> /dev/null || kill -TERM "$child" 2> /dev/null
}
trap stop USR1 TERM
setsid bash "$ROOT/deploy/campaign/sweep.sh" "${args[@]}" &
child=$!
wait "$child"; rc=$?
# wait returns early on a trapped signal: wait again for the run to write its checkpoint.
while kill -0 "$child" 2> /dev/null; do wait "$child"; rc=$?; done
if [ "$requeue" -eq 1 ]; then
  scontrol requeue "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}" || true
  exit 0
fi
exit "$rc"
