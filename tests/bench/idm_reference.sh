#!/usr/bin/env bash
# The rule-based driver as a reference population: every scene at its default agent count,
# 20 episodes each, all agents driven by the IDM driver. One JSON object per scene.
# Usage: tests/bench/idm_reference.sh [EPISODES]   (default 20)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BENCH="${COPO_BUILD_DIR:-$ROOT/build}/tests/bench/copo_sim_bench"
EPISODES="${1:-20}"
for scene in roundabout intersection tollgate bottleneck parking_lot; do
  "$BENCH" --scene "$scene" --policy idm --episodes "$EPISODES" --json
done
