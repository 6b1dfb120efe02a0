#!/usr/bin/env bash
# Faults a long run survives, each bounded in time:
#  1. kill -9 of an actor: the learner reports it gone and keeps training with the other; the
#     restarted actor gets the latest policy and its fragments are trained on again; nothing
#     partial is ever trained on (no malformed rejects).
#  2. kill -9 of the learner: the actors pause; the learner restarted with --resume continues
#     from its last complete checkpoint (iterations go on), a torn temporary file next to it is
#     ignored, and the paused actors resume sampling for it.
# Afterwards /dev/shm holds no Fast DDS file it did not hold before (the killed processes' files
# are removed, those of the test's domain only).
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
PIDS=()
DOMAIN=$((30 + $$ % 20)) RUN="fault-$$"
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; wait 2>/dev/null; "$BUILD/tests/copo_shm_clean" --domain "$DOMAIN" > /dev/null; rm -rf "$TMP"' EXIT
small_config "$TMP/small.pbtxt"
shm_files > "$TMP/shm_before"
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log; do echo "== $f"; tail -15 "$f"; done; exit 1; }
start_learner() {
  "$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" --run-id "$RUN" \
    --domain "$DOMAIN" --checkpoint-every 1 "$@" >> "$TMP/learner.log" 2>&1 &
  LEARNER=$!
}
start_actor() {
  "$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id "$1" --run-id "$RUN" --domain "$DOMAIN" \
    --fragment-length 50 --learner-silence 1 >> "$TMP/actor$1.log" 2>&1 &
  ACTOR[$1]=$!
}
count() { grep -c "$2" "$1" 2>/dev/null || true; }
log_has() { [ "$(count "$1" "$2")" -ge "$3" ]; }
declare -a ACTOR
start_learner
start_actor 0
start_actor 1
train_with_all "$TMP/learner.log" "$TMP/run/progress.csv" 2 0 1 || fail "no training with both actors"

# 1. An actor killed in the middle of its work.
kill -KILL "${ACTOR[1]}"
wait "${ACTOR[1]}" 2>/dev/null
wait_for 30 "the learner reports actor 1 gone" log_has "$TMP/learner.log" "actor 1 gone" 1 || fail "actor 1 not reported gone"
rows=$(($(wc -l < "$TMP/run/progress.csv") - 1))
wait_for 60 "2 iterations with actor 0 alone" rows_at_least "$TMP/run/progress.csv" $((rows + 2)) || fail "training stopped"
start_actor 1
wait_for 60 "actor 1 up again" log_has "$TMP/learner.log" "actor 1 up" 2 || fail "restarted actor not heard"
wait_for 60 "the restarted actor receives a policy" log_has "$TMP/actor1.log" "learner up (policy version [1-9]" 1 \
  || fail "the restarted actor did not get the latest policy"
rows=$(($(wc -l < "$TMP/run/progress.csv") - 1))
wait_for 60 "2 more iterations" rows_at_least "$TMP/run/progress.csv" $((rows + 2)) || fail "no training after restart"

# 2. The learner killed; a torn temporary checkpoint lies next to the last complete one.
kill -KILL "$LEARNER"
wait "$LEARNER" 2>/dev/null
last_iter=$(csv_last "$TMP/run/progress.csv" iteration)
head -c 1000 /dev/urandom > "$TMP/run/checkpoint.bin.tmp"
wait_for 30 "actors pause" log_has "$TMP/actor0.log" "learner silent, pausing" 1 || fail "actor 0 did not pause"
start_learner --resume "$TMP/run/checkpoint.bin"
wait_for 60 "the learner resumes" log_has "$TMP/learner.log" "resumed from" 1 || fail "no resume"
resumed_at=$(sed -n 's/.*resumed from .* at iteration \([0-9]*\),.*/\1/p' "$TMP/learner.log" | tail -1)
[ "$resumed_at" -ge $((last_iter - 1)) ] && [ "$resumed_at" -le "$last_iter" ] \
  || fail "resumed at iteration $resumed_at, the last logged was $last_iter"
rows=$(($(wc -l < "$TMP/run/progress.csv") - 1))
wait_for 60 "2 iterations after the resume" rows_at_least "$TMP/run/progress.csv" $((rows + 2)) || fail "no training after resume"
next=$(csv_column "$TMP/run/progress.csv" iteration | sed -n "$((rows + 1))p")
[ "$next" -eq $((resumed_at + 1)) ] || fail "the first iteration after the resume is $next, expected $((resumed_at + 1))"
kill -TERM "$LEARNER" "${ACTOR[0]}" "${ACTOR[1]}"
for p in "$LEARNER" "${ACTOR[0]}" "${ACTOR[1]}"; do wait "$p" || fail "a process did not exit 0 on SIGTERM"; done
grep -q "rejected [0-9]* fragments: malformed" "$TMP/learner.log" && fail "a partial fragment was seen"
shm_as_found "$TMP/shm_before" "$DOMAIN" || fail "/dev/shm not left as found"
echo "fault test passed: actor killed and restarted, learner killed and resumed at iteration $resumed_at; /dev/shm left as found"
