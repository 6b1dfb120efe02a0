#!/usr/bin/env bash
# Synchronous mode (max_policy_lag 0) is reproducible: one actor sampling the whole batch gives
# the same policy, bit for bit, as copo_train with the same seed; two actors give the same
# policy in two runs. The config's sampling layout is 2 scenes x 50-step fragments, 2 rounds per
# 200-step batch (actor/sampler.h): the actor sends the same fragments in the same turn order.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
small_config "$TMP/small.pbtxt"
digest() { sed -n 's/.*policy parameter digest \([0-9a-f]*\).*/\1/p' "$1"; }
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log; do echo "== $f"; tail -15 "$f"; done; exit 1; }
# run NAME ACTORS: a synchronous distributed run of 3 iterations, the config's layout.
run() {
  local name="$1" actors="$2" domain=$((40 + ($$ + RANDOM) % 20)) pids=()
  "$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/$name" --run-id "$name-$$" \
    --domain "$domain" --max-policy-lag 0 --sync-actors "$actors" --steps 600 > "$TMP/$name.log" 2>&1 &
  local learner=$!
  for ((k = 0; k < actors; k++)); do
    "$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id $k --run-id "$name-$$" \
      --domain "$domain" --learner-timeout 60 > "$TMP/$name-actor$k.log" 2>&1 &
    pids+=($!)
  done
  timeout 120 tail --pid="$learner" -f /dev/null || { kill -KILL "$learner" "${pids[@]}"; fail "$name timed out"; }
  wait "$learner" || fail "$name: learner failed"
  for p in "${pids[@]}"; do wait "$p" || fail "$name: an actor failed"; done
}
"$BUILD/learner/copo_train" --config "$TMP/small.pbtxt" --steps 600 --run-dir "$TMP/single" > "$TMP/single.log" 2>&1 \
  || fail "copo_train failed"
run one 1
[ -n "$(digest "$TMP/single.log")" ] || fail "copo_train printed no digest"
[ "$(digest "$TMP/single.log")" = "$(digest "$TMP/one.log")" ] \
  || fail "synchronous 1-actor run $(digest "$TMP/one.log") != copo_train $(digest "$TMP/single.log")"
run two_a 2
run two_b 2
[ "$(digest "$TMP/two_a.log")" = "$(digest "$TMP/two_b.log")" ] \
  || fail "two synchronous 2-actor runs differ: $(digest "$TMP/two_a.log") vs $(digest "$TMP/two_b.log")"
[ "$(digest "$TMP/two_a.log")" != "$(digest "$TMP/one.log")" ] || fail "2-actor run equals the 1-actor run (seeds not per actor?)"
# The success / crash columns of progress.csv agree too.
cmp <(cut -d, -f1-8 "$TMP/single/progress.csv") <(cut -d, -f1-8 "$TMP/one/progress.csv") \
  || fail "progress.csv of copo_train and the synchronous run differ"
# ends_by_source.csv: per iteration, its sources are the scenes (copo_train) or the actors
# (the learner), and their endings sum to progress.csv's agents_ended.
# ends_check RUN SOURCES [ANY]: the sources each iteration must list, e.g. "0 1"; ANY 1: some
# life must have ended (600 env steps are short: not every run has an ending).
ends_check() {
  awk -F, -v want="$2" -v any="${3:-0}" '
    FNR == 1 { if (NR == 1) for (i = 1; i <= NF; i++) col[$i] = i; next }
    NR == FNR { total[$1] = $col["agents_ended"]; iters++; next }
    { if ($4 != $5 + $6 + $7 + $8) { print "row " FNR ": ended is not the sum of its kinds"; bad = 1 }
      sum[$1] += $4; seen[$1] = seen[$1] (seen[$1] == "" ? "" : " ") $3 }
    END {
      for (i in total) {
        if (seen[i] != want) { print "iteration " i ": sources \"" seen[i] "\", not \"" want "\""; bad = 1 }
        if (sum[i] != total[i]) { print "iteration " i ": " sum[i] " ended, progress.csv says " total[i]; bad = 1 }
        ended += total[i]
      }
      if (iters < 3) { print iters " iterations"; bad = 1 }
      if (any && ended == 0) { print "no life ended: nothing was checked"; bad = 1 }
      exit bad
    }' "$1/progress.csv" "$1/ends_by_source.csv" || fail "$1/ends_by_source.csv does not add up"
}
ends_check "$TMP/single" "0 1" 1
ends_check "$TMP/one" "0"
ends_check "$TMP/two_a" "0 1"
echo "synchronous runs reproduce: $(digest "$TMP/one.log") (1 actor = copo_train), $(digest "$TMP/two_a.log") (2 actors, twice)"
