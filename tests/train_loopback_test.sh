#!/usr/bin/env bash
# One learner and two actors as separate processes on a private domain: the learner trains at
# least 3 iterations on fragments of both actors; policy versions advance on both; progress.csv
# and a checkpoint are written; SIGTERM stops every process with exit code 0 and nothing of
# theirs stays in /dev/shm.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
PIDS=()
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; rm -rf "$TMP"' EXIT
small_config "$TMP/small.pbtxt"
DOMAIN=$((60 + $$ % 20)) RUN="loop-$$"
shm_before=$(shm_count)
"$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" --run-id "$RUN" \
  --domain "$DOMAIN" > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
for k in 0 1; do
  "$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id $k --run-id "$RUN" --domain "$DOMAIN" \
    --fragment-length 50 > "$TMP/actor$k.log" 2>&1 &
  PIDS+=($!)
done
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }
train_with_all "$TMP/learner.log" "$TMP/run/progress.csv" 3 0 1 || fail "no progress"
kill -TERM "${PIDS[@]}"
codes=()
for p in "${PIDS[@]}"; do wait "$p"; codes+=($?); done
PIDS=()
[ "${codes[*]}" = "0 0 0" ] || fail "exit codes on SIGTERM (learner, actor 0, actor 1): ${codes[*]}"
[ -s "$TMP/run/checkpoint.bin" ] || fail "no checkpoint"
for k in 0 1; do
  n=$(sed -n "s/.*actor $k: \([0-9]*\) fragments trained on.*/\1/p" "$TMP/learner.log")
  [ "${n:-0}" -gt 0 ] || fail "no fragment of actor $k was trained on"
  v=$(sed -n 's/.*last policy version \([0-9]*\).*/\1/p' "$TMP/actor$k.log")
  [ "${v:-0}" -ge 2 ] || fail "actor $k ended at policy version '${v}', expected >= 2"
done
grep -q "rejected [1-9]" "$TMP/learner.log" && fail "fragments rejected in a clean run"
[ "$(shm_count)" -le "$shm_before" ] || { ls -la /dev/shm; fail "Fast DDS files left in /dev/shm"; }
echo "loopback training test passed: $(csv_last "$TMP/run/progress.csv" iteration) iterations"
