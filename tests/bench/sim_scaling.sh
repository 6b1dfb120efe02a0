#!/usr/bin/env bash
# Runs copo_sim_bench over 10/20/30/40/48 agents for both scenes and both action sources and
# prints one JSON object per line (the README's speed table comes from this).
# Usage: tests/bench/sim_scaling.sh [STEPS]   (default 3000)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BENCH="${COPO_BUILD_DIR:-$ROOT/build}/tests/bench/copo_sim_bench"
STEPS="${1:-3000}"
for policy in sinusoid follow; do
  for scene in roundabout intersection; do
    for n in 10 20 30 40 48; do
      "$BENCH" --scene "$scene" --agents "$n" --steps "$STEPS" --policy "$policy" --json
    done
  done
done
