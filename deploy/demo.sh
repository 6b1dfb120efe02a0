#!/usr/bin/env bash
# A tour: builds, renders the Roundabout after 200
# steps of the rule-based driver (a top-down frame and a trajectory plot of steps 150-200),
# benchmarks the Roundabout simulator (JSON on stdout), and trains CoPO on a small Intersection
# for 10 k env steps with a learner and two actors on loopback (deploy/train.sh).
# Usage: deploy/demo.sh [--scene NAME] [--out DIR]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
SCENE=roundabout
OUT="$ROOT/runs/demo"
while [ $# -gt 0 ]; do
  case "$1" in
    --scene) SCENE="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
bash "$ROOT/deploy/build.sh"
mkdir -p "$OUT"
"$BUILD/learner/copo_render" --scene "$SCENE" --policy idm --steps 200 --out "$OUT/$SCENE.png"
"$BUILD/learner/copo_render" --scene "$SCENE" --policy idm --steps 200 --trajectory \
  --out "$OUT/$SCENE-trajectory.png"
"$BUILD/tests/bench/copo_sim_bench" --scene "$SCENE" --steps 2000 --json | tee "$OUT/$SCENE-bench.json"
echo "pictures: $OUT/$SCENE.png $OUT/$SCENE-trajectory.png" >&2
# A short distributed training run: one learner and two actors on loopback (Fast DDS).
bash "$ROOT/deploy/train.sh" --scene intersection --algo copo --actors 2 --steps 10240 \
  --set num_agents=10 --run-dir "$OUT/train"
echo "learning curve: $OUT/train/progress.csv" >&2
