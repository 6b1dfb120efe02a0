#!/usr/bin/env bash
# Submits a grid of training runs to Slurm as one job array (one run per task, resumable and
# requeued on preemption or a time limit; deploy/slurm/run_array.sbatch) and a job that depends
# on it and summarises the runs (collect.sbatch). The grid is the campaign's plan
# (deploy/campaign/campaign.sh --list) or one given as deploy/campaign/sweep.sh takes it.
# Usage: deploy/slurm/submit.sh [--plan | --scenes "..." --algos "..." --seeds "..."]
#          [--steps N] [--out DIR] [--collect DIR] [--snapshot-every N] [--max-parallel K]
#          [-- SBATCH_OPTION ...]
#   --out       the run directory, on storage every node sees (default runs/slurm)
#   --collect   as sweep.sh --collect: each finished run's results, then the tables
#   after --, options for sbatch (e.g. --partition=gpu --time=04:00:00 --account=me)
# Prints the array's and the collect job's ids. sacct -j ID (with accounting), or squeue, shows
# the tasks; OUT/slurm/summary.txt lists which runs are finished.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
PLAN=0 SCENES="" ALGOS="" SEEDS="" STEPS="" OUT="$ROOT/runs/slurm" COLLECT="" SNAPSHOT="" MAXPAR=""
SBATCH_ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --plan) PLAN=1; shift ;;
    --scenes) SCENES="${2:?}"; shift 2 ;;
    --algos) ALGOS="${2:?}"; shift 2 ;;
    --seeds) SEEDS="${2:?}"; shift 2 ;;
    --steps) STEPS="${2:?}"; shift 2 ;;
    --out) OUT="${2:?}"; shift 2 ;;
    --collect) COLLECT="${2:?}"; shift 2 ;;
    --snapshot-every) SNAPSHOT="${2:?}"; shift 2 ;;
    --max-parallel) MAXPAR="${2:?}"; shift 2 ;;
    --) shift; SBATCH_ARGS=("$@"); break ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "submit.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
command -v sbatch > /dev/null || { echo "submit.sh: sbatch not found (Slurm's client)" >&2; exit 2; }
mkdir -p "$OUT/slurm"
OUT="$(cd "$OUT" && pwd)"
[ -z "$COLLECT" ] || { mkdir -p "$COLLECT"; COLLECT="$(cd "$COLLECT" && pwd)"; }
GRID="$OUT/slurm/grid.txt"
if [ "$PLAN" -eq 1 ]; then
  bash "$ROOT/deploy/campaign/campaign.sh" --list > "$GRID"
  [ -n "$STEPS" ] || STEPS=1000000
else
  [ -n "$SCENES" ] && [ -n "$ALGOS" ] && [ -n "$SEEDS" ] \
    || { echo "submit.sh: give --plan or --scenes, --algos and --seeds" >&2; exit 2; }
  : > "$GRID"
  for seed in $SEEDS; do for scene in $SCENES; do for algo in $ALGOS; do
    echo "$scene $algo $seed" >> "$GRID"
  done; done; done
fi
n="$(grep -c . "$GRID")"
[ "$n" -gt 0 ] || { echo "submit.sh: the grid is empty" >&2; exit 2; }
export COPO_ROOT="$ROOT" GRID OUT STEPS COLLECT SNAPSHOT
array="$(sbatch --parsable --array="0-$((n - 1))${MAXPAR:+%$MAXPAR}" \
  --output="$OUT/slurm/task_%A_%a.log" --export=ALL "${SBATCH_ARGS[@]}" \
  "$ROOT/deploy/slurm/run_array.sbatch")"
collect="$(sbatch --parsable --dependency="afterany:$array" --output="$OUT/slurm/collect_%j.log" \
  --export=ALL "${SBATCH_ARGS[@]}" "$ROOT/deploy/slurm/collect.sbatch")"
echo "submit.sh: $n runs as array $array, then collect job $collect; runs in $OUT" >&2
echo "$array $collect"
