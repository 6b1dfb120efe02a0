#!/usr/bin/env bash
# Runs copo_sim_bench and prints one JSON object per line (the README's speed tables):
#  1. every scene at its default agent count, with the reference sinusoid actions and with
#     the lane follower;
#  2. the Roundabout and the Intersection over 10/20/30/40/48 agents, both action sources.
# Usage: tests/bench/sim_scaling.sh [STEPS]   (default 3000)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BENCH="${COPO_BUILD_DIR:-$ROOT/build}/tests/bench/copo_sim_bench"
STEPS="${1:-3000}"
for policy in sinusoid follow; do
  for scene in roundabout intersection tollgate bottleneck parking_lot; do
    "$BENCH" --scene "$scene" --steps "$STEPS" --policy "$policy" --json
  done
done
for policy in sinusoid follow; do
  for scene in roundabout intersection; do
    for n in 10 20 30 40 48; do
      "$BENCH" --scene "$scene" --agents "$n" --steps "$STEPS" --policy "$policy" --json
    done
  done
done
