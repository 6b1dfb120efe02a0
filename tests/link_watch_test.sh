#!/usr/bin/env bash
# An actor that the learner does not hear reconnects (actor/link_watch.h). A deaf learner
# (copo_inject --deaf-learner: learner heartbeats and a valid policy, no fragment reader) keeps
# the actor's fragments unacknowledged while the learner looks up; the actor must rebuild its
# participant as a new incarnation within its --link-timeout. Then a real learner starts, and the
# actor's latest incarnation must be heard: trained on, and everything it sent received.
# Usage: tests/link_watch_test.sh ROOT BUILD
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
PIDS=()
DOMAIN=$((40 + $$ % 20)) RUN="deaf-$$"
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; wait 2>/dev/null; "$BUILD/tests/copo_shm_clean" --domain "$DOMAIN" > /dev/null; rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }
small_config "$TMP/small.pbtxt"
shm_files > "$TMP/shm_before"
"$BUILD/tests/copo_inject" --config "$TMP/small.pbtxt" --run-id "$RUN" --domain "$DOMAIN" \
  --deaf-learner 8 > "$TMP/inject.log" 2>&1 &
INJECT=$!
PIDS+=("$INJECT")
"$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id 0 --run-id "$RUN" --domain "$DOMAIN" \
  --fragment-length 50 --link-timeout 2 > "$TMP/actor0.log" 2>&1 &
ACTOR=$!
PIDS+=("$ACTOR")
reconnected() { grep -q "reconnecting as a new incarnation" "$TMP/actor0.log"; }
wait_for 20 "the actor reconnecting from the deaf learner" reconnected || fail "no reconnection"
grep -q "learner up" "$TMP/actor0.log" || fail "the deaf learner never looked up to the actor"
wait "$INJECT" || fail "copo_inject --deaf-learner failed"
"$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" --run-id "$RUN" \
  --domain "$DOMAIN" --steps 1000000000 > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
train_with_all "$TMP/learner.log" "$TMP/run/progress.csv" 2 0 || fail "the reconnected actor not trained on"
kill -TERM "$ACTOR"
wait "$ACTOR" || fail "the actor did not stop cleanly"
kill -TERM "$LEARNER"
wait "$LEARNER" || fail "the learner did not stop cleanly"
line=$(grep "incarnation .* sent .* fragments" "$TMP/actor0.log" | tail -1)
inc=$(echo "$line" | sed -n 's/.*incarnation \([0-9a-f]*\) sent.*/\1/p')
sent=$(echo "$line" | sed -n 's/.* sent \([0-9]*\) fragments (all acknowledged).*/\1/p')
[ -n "$sent" ] || fail "no acknowledged count: $line"
got=$(sed -n "s/.*actor 0 incarnation $inc: \([0-9]*\) fragments received.*/\1/p" "$TMP/learner.log")
[ "$got" = "$sent" ] || fail "incarnation $inc: sent $sent, the learner received '${got}'"
n=$(grep -c "reconnecting as a new incarnation" "$TMP/actor0.log")
shm_as_found "$TMP/shm_before" "$DOMAIN" || fail "/dev/shm not left as found"
echo "link watch test passed: $n reconnection(s) from the deaf learner; then incarnation $inc sent $sent fragments, all received"
