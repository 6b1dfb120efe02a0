#!/usr/bin/env bash
# Distributed training on loopback, end to end and bounded in time: deploy/train.sh starts a
# learner and two actors; the learner trains 2 iterations on their fragments, writes progress
# and a checkpoint, and the actors stop when it is gone.
set -euo pipefail
ROOT="$1"
BUILD="$2"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
cat > "$TMP/small.pbtxt" <<'CFG'
scene { name: "intersection" num_agents: 6 }
algorithm: "copo"
env_steps_per_batch: 200
hidden: 32
max_env_steps: 1000
CFG
shm_before=$(ls /dev/shm 2>/dev/null | grep -c fastrtps || true)
COPO_BUILD_DIR="$BUILD" timeout 120 bash "$ROOT/deploy/train.sh" --config "$TMP/small.pbtxt" --actors 2 --steps 400 \
  --fragment-length 50 --run-dir "$TMP/run" --domain $((80 + $$ % 20)) > "$TMP/out.log" 2>&1 || {
  cat "$TMP/out.log"; echo "FAIL: train.sh failed"; exit 1; }
rows=$(($(wc -l < "$TMP/run/progress.csv") - 1))
[ "$rows" -eq 2 ] || { cat "$TMP/out.log"; echo "FAIL: $rows progress rows, expected 2"; exit 1; }
[ -s "$TMP/run/checkpoint.bin" ] || { echo "FAIL: no checkpoint"; exit 1; }
grep -q "rejected 0" "$TMP/out.log" || { cat "$TMP/out.log"; echo "FAIL: fragments rejected"; exit 1; }
grep -q "sent" "$TMP/run/actor0.log" || { cat "$TMP/run/actor0.log"; echo "FAIL: actor 0 did not stop cleanly"; exit 1; }
shm_after=$(ls /dev/shm 2>/dev/null | grep -c fastrtps || true)
[ "$shm_after" -le "$shm_before" ] || { ls /dev/shm; echo "FAIL: Fast DDS files left in /dev/shm"; exit 1; }
echo "loopback training test passed"
