#!/usr/bin/env bash
# Continuous training with actors restarting: 3 actors; every PERIOD seconds one of them, in
# turn, is killed with -9 and started again (a new incarnation), for DURATION seconds in all
# (default 600 / 60: ten minutes, a restart a minute). Then the actors are stopped (each waits
# until its fragments are acknowledged and prints what it sent), then the learner. Checks:
#  - the learner's accounting adds up: received = trained + rejected + unfinished batch;
#  - no sequence gaps: nothing any incarnation sent between two received fragments was lost;
#  - each final incarnation's "sent N" equals what the learner received from it;
#  - training went on through every restart (iterations after the last one);
#  - /dev/shm holds no Fast DDS file afterwards that it did not hold before;
#  - the learner and the actors, started together, took different participant ids.
# Usage: tests/churn_test.sh ROOT BUILD [DURATION_S] [PERIOD_S]
set -uo pipefail
ROOT="$1" BUILD="$2" DURATION="${3:-600}" PERIOD="${4:-60}"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
PIDS=()
DOMAIN=$((10 + $$ % 20)) RUN="churn-$$"
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; wait 2>/dev/null; "$BUILD/tests/copo_shm_clean" --domain "$DOMAIN" > /dev/null; rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }
small_config "$TMP/small.pbtxt"
shm_files > "$TMP/shm_before"
"$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" --run-id "$RUN" \
  --domain "$DOMAIN" --steps 1000000000 --checkpoint-every 20 > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
declare -a ACTOR STARTS=(0 0 0)
start_actor() {
  STARTS[$1]=$((STARTS[$1] + 1))
  "$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id "$1" --run-id "$RUN" --domain "$DOMAIN" \
    --fragment-length 50 >> "$TMP/actor$1.log" 2>&1 &
  ACTOR[$1]=$!
  PIDS+=($!)
}
for k in 0 1 2; do start_actor $k; done
train_with_all "$TMP/learner.log" "$TMP/run/progress.csv" 2 0 1 2 || fail "no training with 3 actors"
# The four processes started together took four participant ids (they all took id 0 before the
# choice was serialised, shm_space.h, and their ports then went unpaired).
first_ids=$(for f in learner actor0 actor1 actor2; do
  sed -n 's/.*DDS: participant id \([0-9-]*\) on domain.*/\1/p' "$TMP/$f.log" | head -1
done | tr '\n' ' ')
[ "$(echo $first_ids | tr ' ' '\n' | sort -u | wc -l)" = 4 ] || fail "participant ids not distinct: $first_ids"
begin=$(date +%s) restarts=0
while [ $(($(date +%s) - begin + PERIOD)) -le "$DURATION" ]; do
  sleep "$PERIOD"
  k=$((restarts % 3))
  kill -KILL "${ACTOR[$k]}"
  wait "${ACTOR[$k]}" 2>/dev/null
  start_actor $k
  restarts=$((restarts + 1))
  kill -0 "$LEARNER" 2>/dev/null || fail "the learner died after $restarts restarts"
done
# Every latest incarnation got a policy (so it has fragments to account for), then 2 iterations.
ups() { [ "$(grep -c "actor $1: learner up" "$TMP/actor$1.log")" -ge "${STARTS[$1]}" ]; }
for k in 0 1 2; do wait_for 60 "actor $k's latest incarnation up" ups $k || fail "actor $k not up again"; done
sleep 2
rows=$(($(wc -l < "$TMP/run/progress.csv") - 1))
wait_for 60 "2 iterations after the last restart" rows_at_least "$TMP/run/progress.csv" $((rows + 2)) \
  || fail "training stopped after $restarts restarts"
for k in 0 1 2; do kill -TERM "${ACTOR[$k]}"; done
for k in 0 1 2; do wait "${ACTOR[$k]}" || fail "actor $k did not stop cleanly"; done
kill -TERM "$LEARNER"
wait "$LEARNER" || fail "the learner did not stop cleanly"
L="$TMP/learner.log"
grep -q "fragment accounting does not add up" "$L" && fail "the learner's accounting does not add up"
grep "fragment accounting:" "$L" || fail "no accounting line"
gaps=$(sed -n 's/.* \([0-9]*\) sequence gaps in all/\1/p' "$L")
[ "$gaps" = 0 ] || fail "$gaps fragments lost between received ones"
for k in 0 1 2; do
  line=$(grep "incarnation .* sent .* fragments" "$TMP/actor$k.log" | tail -1)
  inc=$(echo "$line" | sed -n 's/.*incarnation \([0-9a-f]*\) sent.*/\1/p')
  sent=$(echo "$line" | sed -n 's/.* sent \([0-9]*\) fragments (all acknowledged).*/\1/p')
  [ -n "$sent" ] || fail "actor $k: no acknowledged count: $line"
  got=$(sed -n "s/.*actor $k incarnation $inc: \([0-9]*\) fragments received.*/\1/p" "$L")
  [ "$got" = "$sent" ] || fail "actor $k ($inc): sent $sent, the learner received '${got}'"
done
shm_as_found "$TMP/shm_before" "$DOMAIN" || fail "/dev/shm not left as found after $restarts kills -9"
echo "churn test passed: /dev/shm left as found; $restarts restarts in ${DURATION}s, $(grep -c "incarnation .*fragments received" "$L") incarnations," \
  "$(grep "fragment accounting:" "$L" | sed 's/.*accounting: //'), 0 gaps"
