#!/usr/bin/env bash
# A learner slower than its actors: N actors (default 8) on this machine feed one learner for
# D seconds. Memory must stay bounded (the actors' sending credit; the learner's queue holds at
# most 64 fragments and drops the oldest, counted; the DDS histories hold 16 per writer). Prints
# one JSON line: the learner's peak RSS, its RSS over time, iterations, fragments trained,
# rejected and dropped, policy lag.
# Usage: tests/bench/overload.sh [--actors N] [--seconds D] [--run-ahead R] [--config FILE]
#   --run-ahead 0 turns the actors' sending credit off: the bounded queue alone bounds memory.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COPO_BUILD_DIR:-$ROOT/build}"
source "$ROOT/deploy/csv.sh"
ACTORS=8 SECONDS_RUN=60 RUN_AHEAD=2 CONFIG="$ROOT/deploy/configs/intersection_copo.pbtxt"
while [ $# -gt 0 ]; do
  case "$1" in
    --actors) ACTORS="$2"; shift 2 ;;
    --seconds) SECONDS_RUN="$2"; shift 2 ;;
    --run-ahead) RUN_AHEAD="$2"; shift 2 ;;
    --config) CONFIG="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "overload.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
TMP="$(mktemp -d)"
PIDS=()
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; rm -rf "$TMP"' EXIT
DOMAIN=$((10 + $$ % 10)) RUN="overload-$$"
"$BUILD/learner/copo_learner" --config "$CONFIG" --run-dir "$TMP/run" --run-id "$RUN" --domain "$DOMAIN" \
  --steps 100000000 > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
for ((k = 0; k < ACTORS; k++)); do
  "$BUILD/actor/copo_actor" --config "$CONFIG" --actor-id $k --run-id "$RUN" --domain "$DOMAIN" \
    --run-ahead "$RUN_AHEAD" > "$TMP/actor$k.log" 2>&1 &
  PIDS+=($!)
done
rss=()
for ((t = 0; t < SECONDS_RUN; t++)); do
  sleep 1
  rss+=($(awk '/VmRSS/ { print int($2 / 1024) }' "/proc/$LEARNER/status"))
done
peak=$(awk '/VmHWM/ { print int($2 / 1024) }' "/proc/$LEARNER/status")
kill -TERM "${PIDS[@]}"
for p in "${PIDS[@]}"; do wait "$p" || true; done
PIDS=()
csv="$TMP/run/progress.csv"
iters=$(($(wc -l < "$csv") - 1))
trained=$(csv_last "$csv" fragments)
rejected=$(csv_last "$csv" rejected)
maxlag=$(csv_column "$csv" policy_lag | awk 'BEGIN { m = 0 } { if ($1 > m) m = $1 } END { print m }')
samples=$(IFS=,; echo "${rss[*]}")
dropped=$(sed -n 's/.* \([0-9]*\) dropped (queue full).*/\1/p' "$TMP/learner.log" | tail -1)
echo "{\"actors\": $ACTORS, \"seconds\": $SECONDS_RUN, \"run_ahead\": $RUN_AHEAD, \"learner_peak_rss_mb\": $peak, \"iterations\": $iters, \"fragments_trained\": ${trained:-0}, \"rejected\": ${rejected:-0}, \"dropped\": ${dropped:-0}, \"max_mean_policy_lag\": $maxlag, \"learner_rss_mb_per_s\": [$samples]}"
