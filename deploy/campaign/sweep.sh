#!/usr/bin/env bash
# A grid of training runs (scenes x algorithms x seeds), one after another, resumable: a run
# that was stopped (Ctrl-C, a killed process, a replaced machine with the run directory copied
# over) continues from its last checkpoint; a finished run is skipped. Several machines: give
# each its own --shard K/N (run i goes to machine i mod N).
# Usage: deploy/campaign/sweep.sh [--scenes "intersection roundabout"] [--algos "copo ipo"]
#          [--seeds "0 1 2"] [--steps N] [--out runs/sweep] [--shard K/N] [--distributed]
#          [--snapshot-every N] [--collect DEST]
#   --snapshot-every  keep a copy of each run's checkpoint every N env steps (default 100000;
#                  0: none) in RUN_DIR/snapshots/, which deploy/campaign/report.sh evaluates
#   --collect     when a run finishes, leave what git keeps of it in DEST/RUN (deploy/campaign/collect_run.sh:
#                  progress.csv, policy export, test evaluations under the three protocols)
#   --distributed  train each run with deploy/train.sh (learner + 2 actors) instead of copo_train
# Set COPO_BUILD_DIR to use another build (e.g. one configured with -DCOPO_NATIVE=ON).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
source "$ROOT/deploy/csv.sh"
SCENES="intersection roundabout" ALGOS="copo ipo" SEEDS="0" STEPS="" OUT="$ROOT/runs/sweep"
SHARD="0/1" DISTRIBUTED=0 SNAPSHOT=100000 COLLECT=""
while [ $# -gt 0 ]; do
  case "$1" in
    --scenes) SCENES="${2:?--scenes needs a list}"; shift 2 ;;
    --algos) ALGOS="${2:?--algos needs a list}"; shift 2 ;;
    --seeds) SEEDS="${2:?--seeds needs a list}"; shift 2 ;;
    --steps) STEPS="${2:?--steps needs a number}"; shift 2 ;;
    --out) OUT="${2:?--out needs a directory}"; shift 2 ;;
    --shard) SHARD="${2:?--shard needs K/N}"; shift 2 ;;
    --distributed) DISTRIBUTED=1; shift ;;
    --collect) COLLECT="${2:?--collect needs a directory}"; shift 2 ;;
    --snapshot-every) SNAPSHOT="${2:?--snapshot-every needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "sweep.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
K="${SHARD%/*}" N="${SHARD#*/}"
case "$K/$N" in *[!0-9/]*|/*|*/) echo "sweep.sh: --shard needs K/N with whole numbers, got '$SHARD'" >&2; exit 2 ;; esac
[ "$K" -lt "$N" ] || { echo "sweep.sh: --shard $SHARD: K must be below N" >&2; exit 2; }
case "$SNAPSHOT" in ''|*[!0-9]*) echo "sweep.sh: --snapshot-every needs a whole number, got '$SNAPSHOT'" >&2; exit 2 ;; esac
[ -z "$STEPS" ] || case "$STEPS" in *[!0-9]*) echo "sweep.sh: --steps needs a whole number, got '$STEPS'" >&2; exit 2 ;; esac
for s in $SEEDS; do case "$s" in *[!0-9]*) echo "sweep.sh: seed '$s' is not a whole number" >&2; exit 2 ;; esac; done
[ -x "$BUILD/learner/copo_train" ] || bash "$ROOT/deploy/build.sh"
mkdir -p "$OUT"
i=-1
for scene in $SCENES; do
  for algo in $ALGOS; do
    cfg="$ROOT/deploy/configs/${scene}_${algo}.pbtxt"
    [ -f "$cfg" ] || { echo "sweep.sh: no config $cfg" >&2; exit 2; }
    for seed in $SEEDS; do
      i=$((i + 1))
      [ $((i % N)) -eq "$K" ] || continue
      dir="$OUT/${scene}_${algo}_s${seed}"
      # Several sweeps over one grid (lanes of a campaign) share the work: the first to lock a
      # run trains it, the others pass it by. The lock goes with the process (fd 9, closed by the
      # next run's lock or at exit), so a killed lane leaves nothing to clear.
      mkdir -p "$OUT/.locks"
      exec 9> "$OUT/.locks/$(basename "$dir")"
      if ! flock -n 9; then
        echo "sweep: $dir is being trained by another sweep, skipped" >&2
        continue
      fi
      # Collected on another machine (its run directory is not here): already done.
      if [ -n "$COLLECT" ] && [ ! -d "$dir" ] && [ -f "$COLLECT/$(basename "$dir")/protocols.csv" ]; then
        echo "sweep: $dir collected in $COLLECT, skipped" >&2
        continue
      fi
      if [ -f "$dir/done" ]; then
        echo "sweep: $dir finished, skipped" >&2
        # A run that finished before its collection (a stop in between) is collected now.
        [ -z "$COLLECT" ] || [ -f "$COLLECT/$(basename "$dir")/protocols.csv" ] || bash "$ROOT/deploy/campaign/collect_run.sh" "$dir" "$COLLECT"
        continue
      fi
      mkdir -p "$dir"
      echo "sweep: $dir" >&2
      if [ "$DISTRIBUTED" -eq 1 ]; then
        if [ -f "$dir/checkpoint.bin" ] && [ -f "$dir/run_id" ]; then
          bash "$ROOT/deploy/train.sh" --resume "$dir" --snapshot-every "$SNAPSHOT" ${STEPS:+--steps "$STEPS"}
        else
          bash "$ROOT/deploy/train.sh" --config "$cfg" --seed "$seed" --run-dir "$dir" --snapshot-every "$SNAPSHOT" ${STEPS:+--steps "$STEPS"}
        fi
      else
        args=(--config "$cfg" --seed "$seed" --run-dir "$dir" --snapshot-every "$SNAPSHOT" ${STEPS:+--steps "$STEPS"})
        [ -f "$dir/checkpoint.bin" ] && args+=(--resume "$dir/checkpoint.bin")
        # The log's tee ignores TERM and INT: a scheduler (Slurm's requeue, a time limit) signals
        # every process of the job, and a tee gone first would kill copo_train with SIGPIPE before
        # it writes its checkpoint; tee ends when copo_train closes the pipe.
        if ! "$BUILD/learner/copo_train" "${args[@]}" 2>&1 | (trap '' TERM INT; exec tee -a "$dir/train.log"); then
          echo "sweep.sh: $dir failed (see $dir/train.log)" >&2
          exit 1
        fi
      fi
      # Finished only when the budget was reached (a signal leaves the run resumable).
      last=$(csv_last "$dir/progress.csv" env_steps)
      budget="${STEPS:-$(sed -n 's/^max_env_steps: *\([0-9]*\).*/\1/p' "$cfg" | head -1)}"
      if [ -n "$budget" ] && [ "${last:-0}" -ge "$budget" ]; then date -u +%FT%TZ > "$dir/done"; else exit 130; fi
      [ -z "$COLLECT" ] || bash "$ROOT/deploy/campaign/collect_run.sh" "$dir" "$COLLECT"
    done
  done
done
exec 9>&-
echo "sweep: all runs of shard $SHARD finished under $OUT" >&2
