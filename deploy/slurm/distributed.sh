#!/usr/bin/env bash
# Submits one distributed training run to Slurm (deploy/slurm/distributed.sbatch): the learner on
# the allocation's first node, ACTORS actors on each node, peers from Slurm's node list, DDS
# Security material made once in the run directory.
# Usage: deploy/slurm/distributed.sh --config FILE [--nodes N] [--actors-per-node K]
#          [--steps N] [--run-dir DIR] [--insecure] [-- SBATCH_OPTION ...]
#   --nodes     nodes of the allocation (default 2); --actors-per-node: actors on each (default 1)
#   --run-dir   on storage every node sees (default runs/slurm-distributed), with the repository
#   after --, options for sbatch (e.g. --partition=cpu --time=04:00:00 --account=me)
# Prints the job id. The learner's progress.csv and checkpoint are in the run directory, the
# actors' logs in RUN_DIR/actors_NODE/, the job's log in RUN_DIR/job_ID.log.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
CONFIG="" NODES=2 PER_NODE=1 STEPS="" RUN_DIR="$ROOT/runs/slurm-distributed" INSECURE=0 SBATCH_ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --config) CONFIG="${2:?--config needs a file}"; shift 2 ;;
    --nodes) NODES="${2:?--nodes needs a number}"; shift 2 ;;
    --actors-per-node) PER_NODE="${2:?--actors-per-node needs a number}"; shift 2 ;;
    --steps) STEPS="${2:?--steps needs a number}"; shift 2 ;;
    --run-dir) RUN_DIR="${2:?--run-dir needs a directory}"; shift 2 ;;
    --insecure) INSECURE=1; shift ;;
    --) shift; SBATCH_ARGS=("$@"); break ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "distributed.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
command -v sbatch > /dev/null || { echo "distributed.sh: sbatch not found (Slurm's client)" >&2; exit 2; }
[ -n "$CONFIG" ] && [ -f "$CONFIG" ] || { echo "distributed.sh: --config FILE is required (got '$CONFIG')" >&2; exit 2; }
for v in NODES PER_NODE; do
  [[ "${!v}" =~ ^[1-9][0-9]*$ ]] || { echo "distributed.sh: --${v,,} '${!v}' is not a positive number" >&2; exit 2; }
done
mkdir -p "$RUN_DIR"
RUN_DIR="$(cd "$RUN_DIR" && pwd)" CONFIG="$(cd "$(dirname "$CONFIG")" && pwd)/$(basename "$CONFIG")"
export COPO_ROOT="$ROOT" CONFIG RUN_DIR STEPS ACTORS_PER_NODE="$PER_NODE" INSECURE
job="$(sbatch --parsable --nodes="$NODES" --output="$RUN_DIR/job_%j.log" --export=ALL \
  "${SBATCH_ARGS[@]}" "$ROOT/deploy/slurm/distributed.sbatch")"
echo "distributed.sh: job $job, $NODES node(s) x $PER_NODE actor(s); run in $RUN_DIR" >&2
echo "$job"
