#!/usr/bin/env bash
# Re-records tests/data/metadrive/ from MetaDrive 0.2.5 (built as ../shared/tools/metadrive/
# README.md says; pass its env.sh): the single-vehicle dynamics traces, the multi-agent traces
# (observations only in each agent's first row, to keep the data small) and the geometry dumps.
# The action programs are the reference pack's. About 10 minutes on 2 cores.
# Usage: tests/fidelity/record/record_all.sh METADRIVE_ENV_SH [REFERENCE_DIR] [OUT_DIR]
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../../.." && pwd)"
ENV_SH="${1:?usage: record_all.sh METADRIVE_ENV_SH [REFERENCE_DIR] [OUT_DIR]}"
REF="${2:-$ROOT/../shared/reference/metadrive}"
OUT="${3:-$ROOT/tests/data/metadrive}"
TOOLS="$(cd "$REF/../../tools/metadrive" 2> /dev/null && pwd || true)"
# shellcheck disable=SC1090
source "$ENV_SH"
PY=/usr/bin/python3
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$OUT/dynamics" "$OUT/multiagent" "$OUT/geometry"
for scene in intersection roundabout; do
  for actions in "$REF"/dynamics/actions/*.csv; do
    program="$(basename "$actions" .csv)"
    $PY "$HERE/record_metadrive.py" --scene "$scene" --seed 0 --num-agents 1 --no-terminate \
      --actions "$actions" --steps 200 --out "$tmp/${scene}_$program.csv" > /dev/null 2>&1
    gzip -9n -c "$tmp/${scene}_$program.csv" > "$OUT/dynamics/${scene}_$program.csv.gz"
  done
done
for scene in intersection roundabout tollgate bottleneck parkinglot; do
  for seed in 0 1; do
    # The Parking Lot's destinations iterate a Python set of roads: fixed string hashing.
    PYTHONHASHSEED=0 $PY "$HERE/record_metadrive.py" --scene "$scene" --seed "$seed" --obs first \
      --actions "$REF/multiagent/${scene}_seed${seed}_actions.csv.gz" --steps 300 \
      --out "$tmp/${scene}_seed$seed.csv" > /dev/null 2>&1
    gzip -9n -c "$tmp/${scene}_seed$seed.csv" > "$OUT/multiagent/${scene}_seed$seed.csv.gz"
  done
  if [ -n "$TOOLS" ] && [ -f "$TOOLS/dump_geometry.py" ]; then
    PYTHONHASHSEED=0 $PY "$TOOLS/dump_geometry.py" --scene "$scene" --seed 0 --out "$tmp/$scene.json" > /dev/null 2>&1
    gzip -9n -c "$tmp/$scene.json" > "$OUT/geometry/$scene.json.gz"
  else
    gzip -9n -c "$REF/geometry/$scene.json" > "$OUT/geometry/$scene.json.gz"
  fi
done
# One trace with every row's observation (the Roundabout, seed 0, 120 steps): copo_replay then
# compares the observations after step 0 too, where the poses still agree.
mkdir -p "$OUT/multiagent_full"
$PY "$HERE/record_metadrive.py" --scene roundabout --seed 0 --obs all \
  --actions "$REF/multiagent/roundabout_seed0_actions.csv.gz" --steps 120 \
  --out "$tmp/roundabout_seed0_120.csv" > /dev/null 2>&1
gzip -9n -c "$tmp/roundabout_seed0_120.csv" > "$OUT/multiagent_full/roundabout_seed0_120.csv.gz"
# A trained policy's drive: our campaign's roundabout_copo_s0 export driving MetaDrive's Roundabout
# (episode seed 1000, 240 steps; needs this project's Python package, build/python).
mkdir -p "$OUT/drive"
PYTHONPATH="${PYTHONPATH:+$PYTHONPATH:}$ROOT/build/python" $PY "$ROOT/tests/fidelity/metadrive/drive_our_policies.py" \
  --runs roundabout_copo_s0 --episodes 1 --out "$tmp/drive.csv" \
  --trace-out "$tmp/drive_{run}.csv" --trace-steps 240 > /dev/null 2>&1
gzip -9n -c "$tmp/drive_roundabout_copo_s0.csv" > "$OUT/drive/roundabout_copo_s0_seed1000_240.csv.gz"
# And a policy trained on road network version 2 driving MetaDrive's Bottleneck (seed 1000, 200
# steps): its agents reach the yellow line and the westward destination.
PYTHONPATH="${PYTHONPATH:+$PYTHONPATH:}$ROOT/build/python" $PY "$ROOT/tests/fidelity/metadrive/drive_our_policies.py" \
  --runs bottleneck_copo_network2_s0 --episodes 1 --out "$tmp/drive.csv" \
  --trace-out "$tmp/drive_{run}.csv" --trace-steps 200 > /dev/null 2>&1
gzip -9n -c "$tmp/drive_bottleneck_copo_network2_s0.csv" > "$OUT/drive/bottleneck_copo_network2_s0_seed1000_200.csv.gz"
du -sh "$OUT"
