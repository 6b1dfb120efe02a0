#!/usr/bin/env bash
# DDS Security: a run secured with deploy/security/make_certs.sh trains; while it does, three
# intruders probe it with copo_inject --probe (each for a few seconds):
#   - no credentials at all: matches nothing, reads no policy, injects nothing;
#   - a certificate of another CA (its own make_certs.sh): the same;
#   - a genuine actor certificate trying to publish policies: refused (permissions), though the
#     same identity may read policies and offer fragments (the control that shows the probe works).
# The learner trains on the real actor's fragments only, and rejects nothing.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
PIDS=()
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; wait 2>/dev/null; rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log "$TMP"/*.json; do echo "== $f"; tail -15 "$f"; done; exit 1; }
small_config "$TMP/small.pbtxt"
DOMAIN=$((80 + $$ % 20)) RUN="secure-$$"
bash "$ROOT/deploy/security/make_certs.sh" "$TMP/sec" > /dev/null || fail "make_certs.sh failed"
bash "$ROOT/deploy/security/make_certs.sh" "$TMP/other" > /dev/null || fail "make_certs.sh (other CA) failed"
bash "$ROOT/deploy/security/make_certs.sh" "$TMP/sec" > /dev/null 2>&1 && fail "make_certs.sh overwrote material"
# Bad material is named before any DDS work.
out=$("$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --run-id x --domain "$DOMAIN" --secure "$TMP/nothing" 2>&1)
echo "$out" | grep -q "$TMP/nothing" || fail "a missing --secure directory was not named: $out"

"$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" --run-id "$RUN" \
  --domain "$DOMAIN" --secure "$TMP/sec" --steps 100000000 > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
"$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id 0 --run-id "$RUN" --domain "$DOMAIN" \
  --secure "$TMP/sec" > "$TMP/actor.log" 2>&1 &
PIDS+=($!)
train_with_all "$TMP/learner.log" "$TMP/run/progress.csv" 1 0 || fail "the secured run did not train"

probe() {  # probe NAME ARGS...: JSON of copo_inject --probe into $TMP/NAME.json
  local name="$1"; shift
  timeout 60 "$BUILD/tests/copo_inject" --config "$TMP/small.pbtxt" --run-id "$RUN" --domain "$DOMAIN" \
    --probe 4 "$@" > "$TMP/$name.json" 2> "$TMP/$name.log" || fail "probe $name failed"
}
probe open
probe other_ca --secure "$TMP/other"
probe actor_forger --secure "$TMP/sec" --secure-role actor --forge-policy
for name in open other_ca; do
  [ "$(json_field "$TMP/$name.json" policies_received)" = 0 ] || fail "$name read policies"
  [ "$(json_field "$TMP/$name.json" fragment_readers_matched)" = 0 ] || fail "$name reached the learner's fragment reader"
done
[ "$(json_field "$TMP/actor_forger.json" policy_writer)" = refused ] || fail "an actor identity could publish policies"
[ "$(json_field "$TMP/actor_forger.json" policies_received)" -gt 0 ] || fail "control: a genuine actor identity read no policy"
[ "$(json_field "$TMP/actor_forger.json" fragment_readers_matched)" -ge 1 ] || fail "control: a genuine actor identity matched no learner"
rows=$(($(wc -l < "$TMP/run/progress.csv") - 1))
wait_for 60 "2 more iterations after the probes" rows_at_least "$TMP/run/progress.csv" $((rows + 2)) || fail "training stopped"
kill -TERM "$LEARNER"
wait "$LEARNER" || fail "the learner did not stop cleanly"
grep -q "actor 0: [1-9][0-9]* fragments trained on" "$TMP/learner.log" || fail "no fragments of actor 0 trained on"
# The genuine-identity control offered fragments of a made-up actor 77 at policy version 0: they
# are judged by the gate (stale), never trained on. Nobody else got through.
grep "fragments trained on" "$TMP/learner.log" | grep -v "actor 0:" | grep -v "actor 77: 0 fragments trained on" \
  && fail "fragments of someone else were trained on"
echo "secure test passed: secured run trained; open and other-CA intruders reached nothing; actor identity refused as policy writer"
