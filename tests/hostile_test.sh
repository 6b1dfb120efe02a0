#!/usr/bin/env bash
# A hostile peer (copo_inject) publishes malformed and forged fragments into a synchronous run.
# The learner refuses every one with the expected reason, logs at most one line per reason,
# stays up, and trains exactly as in the same run without the intruder (same policy digest).
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
PIDS=()
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; rm -rf "$TMP"' EXIT
small_config "$TMP/small.pbtxt"
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log "$TMP"/*.json; do echo "== $f"; tail -25 "$f"; done; exit 1; }
digest() { sed -n 's/.*policy parameter digest \([0-9a-f]*\).*/\1/p' "$1"; }
run() {  # run NAME [inject]
  local name="$1" domain=$((40 + ($$ + RANDOM) % 20)) run="$1-$$"
  "$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/$name" --run-id "$run" \
    --domain "$domain" --max-policy-lag 0 --steps 6000 --max-fragment-transitions 20000 > "$TMP/$name.log" 2>&1 &
  local learner=$!
  PIDS+=("$learner")
  # The intruder goes first and is done (its samples acknowledged by the learner) before the
  # actor starts, so that it cannot miss the run however fast the machine trains.
  if [ "${2:-}" = inject ]; then
    "$BUILD/tests/copo_inject" --config "$TMP/small.pbtxt" --run-id "$run" --domain "$domain" --copies 2 \
      > "$TMP/inject.json" 2> "$TMP/inject.log" || fail "copo_inject failed"
  fi
  "$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id 0 --run-id "$run" --domain "$domain" \
    --learner-timeout 60 > "$TMP/$name-actor.log" 2>&1 &
  local actor=$!
  PIDS+=("$actor")
  timeout 150 tail --pid="$learner" -f /dev/null || fail "$name did not finish"
  wait "$learner" || fail "$name: the learner failed"
  wait "$actor" || fail "$name: the actor failed"
}
run clean
run attacked inject
[ -n "$(digest "$TMP/clean.log")" ] || fail "no digest"
[ "$(digest "$TMP/clean.log")" = "$(digest "$TMP/attacked.log")" ] \
  || fail "the intruder changed training: $(digest "$TMP/attacked.log") vs clean $(digest "$TMP/clean.log")"
# Every expected reason was counted as expected.
got() { sed -n "s/.*rejected \([0-9]*\) fragments: $1\$/\1/p" "$TMP/attacked.log"; }
python3 - "$TMP/inject.json" > "$TMP/expected.txt" <<'PY' || fail "bad JSON from copo_inject"
import json, sys
line = [l for l in open(sys.argv[1]) if l.startswith("{")][-1]  # logs may precede it
for k, v in json.loads(line)["expected"].items():
    print("%s\t%d" % (k, v))
PY
while IFS=$'\t' read -r reason n; do
  [ "$(got "$reason")" = "$n" ] || fail "reason '$reason': counted '$(got "$reason")', expected $n"
  lines=$(grep -c "rejected fragment .*: $reason" "$TMP/attacked.log")
  [ "$lines" -le 1 ] || fail "reason '$reason' logged $lines times (rate limit)"
done < "$TMP/expected.txt"
# The first copy of the replayed fragment and the negative actor id: refused as not in the
# synchronous set, or as stale when the run had moved on by then (3 in all with 2 copies).
other=$(( $(got "actor outside the synchronous set" || true) + 0 ))
stale=$(got "stale policy"); other=$((other + ${stale:-0}))
[ "$other" -eq 3 ] || fail "forged valid fragments: $other refused as outside the set or stale, expected 3"
grep -q "rejected" "$TMP/clean.log" && grep -q "rejected [1-9][0-9]* fragments" "$TMP/clean.log" && fail "the clean run rejected fragments"
echo "hostile input test passed: $(grep -c . "$TMP/expected.txt") reasons, training unchanged ($(digest "$TMP/clean.log"))"
