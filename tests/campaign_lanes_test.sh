#!/usr/bin/env bash
# deploy/campaign/campaign_lanes.sh: a lane started from a frozen copy trains the plan's first run in the
# background, status names it, a second start keeps it, --refreeze is refused while it runs,
# and stop ends the whole process group with the run's checkpoint written, so a start resumes.
set -uo pipefail
ROOT="${1:?source dir}" BUILD="${2:?build dir}"
export COPO_BUILD_DIR="$BUILD"
TMP="$(mktemp -d)"
LANES=(bash "$ROOT/deploy/campaign/campaign_lanes.sh")
OPTS=(--lanes 1 --out "$TMP/camp" --collect "$TMP/collected" --freeze "$TMP/frozen")
cleanup() { "${LANES[@]}" stop "${OPTS[@]}" > /dev/null 2>&1; rm -rf "$TMP"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; [ -f "$TMP/frozen/lane1.log" ] && tail -20 "$TMP/frozen/lane1.log"; exit 1; }

"${LANES[@]}" start --lanes 0 "${OPTS[@]:2}" > "$TMP/log" 2>&1 && fail "--lanes 0 was accepted"
grep -q "not a positive number" "$TMP/log" || fail "--lanes 0: no reason: $(cat "$TMP/log")"
"${LANES[@]}" start --until "someday" "${OPTS[@]}" > "$TMP/log" 2>&1 && fail "a bad --until was accepted"
grep -q "until 'someday' is not a time" "$TMP/log" || fail "bad --until: no reason: $(cat "$TMP/log")"
own_group="$(cat /proc/self/autogroup 2> /dev/null || true)"
"${LANES[@]}" start "${OPTS[@]}" > "$TMP/log" 2>&1 || fail "start: $(cat "$TMP/log")"
grep -q "lane 1: started" "$TMP/log" || fail "start: $(cat "$TMP/log")"
# The lane's autogroup is lowered, not the caller's (where the kernel has autogroups).
[ "$(cat /proc/self/autogroup 2> /dev/null || true)" = "$own_group" ] || fail "start changed the caller's autogroup: $(cat /proc/self/autogroup)"
if [ -f "/proc/$(cat "$TMP/frozen/lane1.pid")/autogroup" ]; then
  grep -q "nice 19" "/proc/$(cat "$TMP/frozen/lane1.pid")/autogroup" || fail "lane autogroup: $(cat "/proc/$(cat "$TMP/frozen/lane1.pid")/autogroup")"
fi
[ -x "$TMP/frozen/build/learner/copo_train" ] && [ -f "$TMP/frozen/root/deploy/campaign/campaign.sh" ] && [ -f "$TMP/frozen/root/deploy/lib.sh" ] || fail "no frozen copy"
run="$TMP/camp/intersection_copo_s5"
for _ in $(seq 1 240); do
  [ "$(wc -l < "$run/progress.csv" 2> /dev/null || echo 0)" -ge 2 ] && break
  sleep 1
done
[ "$(wc -l < "$run/progress.csv" 2> /dev/null || echo 0)" -ge 2 ] || fail "the lane wrote no training iteration in 240 s"
"${LANES[@]}" status "${OPTS[@]}" > "$TMP/log" 2>&1 || fail "status: $(cat "$TMP/log")"
grep -Eq "^lane1: running \(pid [0-9]+\), training intersection_copo_s5, [0-9]+ of 1000000 env steps, [0-9]+ env steps/s, about [0-9]+ min left$" "$TMP/log" || fail "status: $(cat "$TMP/log")"
grep -q "^0 of [0-9]* runs collected" "$TMP/log" || fail "status tally: $(cat "$TMP/log")"
"${LANES[@]}" start "${OPTS[@]}" > "$TMP/log" 2>&1 || fail "second start: $(cat "$TMP/log")"
grep -q "lane 1: already running" "$TMP/log" || fail "second start: $(cat "$TMP/log")"
"${LANES[@]}" start --refreeze "${OPTS[@]}" > "$TMP/log" 2>&1 && fail "--refreeze was accepted with a lane running"
grep -q "lane1 is running: stop the lanes before --refreeze" "$TMP/log" || fail "--refreeze: no reason: $(cat "$TMP/log")"
pgid="$(cat "$TMP/frozen/lane1.pid")"
"${LANES[@]}" stop "${OPTS[@]}" > "$TMP/log" 2>&1 || fail "stop: $(cat "$TMP/log")"
grep -q "stopped 1 lane(s)" "$TMP/log" || fail "stop: $(cat "$TMP/log")"
pgrep -g "$pgid" > /dev/null && fail "processes of the lane are left: $(pgrep -g "$pgid" -a)"
[ -s "$run/checkpoint.bin" ] || fail "stopping the lane wrote no checkpoint"
"${LANES[@]}" status "${OPTS[@]}" > "$TMP/log" 2>&1 || fail "status after stop: $(cat "$TMP/log")"
grep -q "^lane1: not running$" "$TMP/log" || fail "status after stop: $(cat "$TMP/log")"
echo "campaign lanes: PASS"
