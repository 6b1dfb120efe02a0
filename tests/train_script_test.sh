#!/usr/bin/env bash
# deploy/train.sh end to end: a short run, then --resume continues it from its checkpoint (the
# iteration and env-step counters go on, progress.csv is appended); bad arguments are refused
# with a message naming them.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
small_config "$TMP/small.pbtxt"
fail() { echo "FAIL: $*"; cat "$TMP/out.log" 2>/dev/null | tail -30; exit 1; }
export COPO_BUILD_DIR="$BUILD"
DOMAIN=$((20 + $$ % 20))
shm_before=$(shm_count)
timeout 150 bash "$ROOT/deploy/train.sh" --config "$TMP/small.pbtxt" --actors 2 --steps 400 --fragment-length 50 \
  --run-dir "$TMP/run" --domain "$DOMAIN" > "$TMP/out.log" 2>&1 || fail "train.sh failed"
rows_at_least "$TMP/run/progress.csv" 2 || fail "no progress rows"
for f in config.pbtxt run_id checkpoint.bin learner.log actor0.log actor1.log; do
  [ -s "$TMP/run/$f" ] || fail "run directory lacks $f"
done
timeout 150 bash "$ROOT/deploy/train.sh" --resume "$TMP/run" --steps 800 --fragment-length 50 --domain "$DOMAIN" \
  > "$TMP/out.log" 2>&1 || fail "train.sh --resume failed"
iters=$(csv_column "$TMP/run/progress.csv" iteration | tr '\n' ' ')
[ "$iters" = "1 2 3 4 " ] || fail "iterations after resume: '$iters', expected 1 2 3 4"
steps=$(csv_last "$TMP/run/progress.csv" env_steps)
[ "$steps" -ge 800 ] || fail "env steps after resume: $steps"
grep -q "resumed from" "$TMP/run/learner.log" || fail "the learner did not resume"
[ "$(shm_count)" -le "$shm_before" ] || fail "Fast DDS files left in /dev/shm"
expect_refusal() {
  local pattern="$1"
  shift
  bash "$ROOT/deploy/train.sh" "$@" > "$TMP/bad.log" 2>&1 && fail "train.sh $* succeeded"
  grep -q -- "$pattern" "$TMP/bad.log" || { cat "$TMP/bad.log"; fail "train.sh $*: message lacks '$pattern'"; }
}
expect_refusal "--actors needs a whole number" --actors two
expect_refusal "no run directory" --resume "$TMP/nothing"
expect_refusal "no config" --scene moon
expect_refusal "unknown argument '--bogus'" --bogus
expect_refusal "--steps needs a value" --steps
echo "train.sh test passed: resumed to $steps env steps"
