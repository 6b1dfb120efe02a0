#!/usr/bin/env bash
# copo_monitor against live loopback runs on a private domain:
#   - bad flags exit 2 with a message;
#   - a learner and 2 actors: `--json` lines show the learner and both actors alive, with a
#     rising iteration; after kill -9 of actor 1 it is shown gone within the actor timeout
#     (5 s, the learner's too), actor 0 still alive; `--once` prints one snapshot and exits 0;
#     the learner never counts the monitor as an actor;
#   - under --secure: the monitor identity reads the heartbeats; a monitor without credentials
#     hears nothing; a policy reader with the monitor identity is refused (copo_inject --probe);
#   - afterwards /dev/shm holds no Fast DDS file it did not hold before.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
PIDS=()
trap 'kill -KILL "${PIDS[@]}" 2>/dev/null; wait 2>/dev/null; "$BUILD/tests/copo_shm_clean" --domain "$DOMAIN" > /dev/null; rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log "$TMP"/*.jsonl; do echo "== $f"; tail -8 "$f"; done; exit 1; }
MONITOR="$BUILD/learner/copo_monitor"
small_config "$TMP/small.pbtxt"
# Domains 1..6: no other test uses them.
DOMAIN=$((1 + $$ % 6)) RUN="monitor-$$" TIMEOUT_S=5
shm_files > "$TMP/shm_before"

# Bad flags: exit 2, naming the problem.
expect_bad() {  # expect_bad PATTERN ARGS...
  local pattern="$1" out code
  shift
  out=$("$MONITOR" "$@" 2>&1)
  code=$?
  [ "$code" = 2 ] || fail "copo_monitor $*: exit code $code, expected 2 ($out)"
  echo "$out" | grep -q -- "$pattern" || fail "copo_monitor $*: no '$pattern' in: $out"
}
expect_bad "--run-id" --domain "$DOMAIN"
expect_bad "--actor-timeout" --run-id x --actor-timeout -1
expect_bad "--transport" --run-id x --transport carrier-pigeon
expect_bad "--bogus" --run-id x --bogus
expect_bad "--wait" --run-id x --once --wait 0

# json_check FILE EXPR: EXPR (python, over `d`, the last JSON line of FILE) is true.
json_check() {
  python3 - "$1" "$2" <<'PY'
import json, sys
lines = [l for l in open(sys.argv[1]) if l.startswith("{")]
if not lines: sys.exit(1)
d = json.loads(lines[-1])
actors = {a["id"]: a for a in d["actors"]}
sys.exit(0 if eval("(" + sys.argv[2] + ")") else 1)
PY
}
json_value() {  # json_value FILE EXPR: prints EXPR over the last JSON line
  python3 -c 'import json,sys; d=json.loads([l for l in open(sys.argv[1]) if l.startswith("{")][-1]); actors={a["id"]: a for a in d["actors"]}; print(eval(sys.argv[2]))' "$1" "$2"
}

"$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" --run-id "$RUN" \
  --domain "$DOMAIN" --actor-timeout "$TIMEOUT_S" --steps 100000000 > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
for k in 0 1; do
  "$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id $k --run-id "$RUN" --domain "$DOMAIN" \
    > "$TMP/actor$k.log" 2>&1 &
  PIDS+=($!)
  ACTOR[$k]=$!
done
train_with_all "$TMP/learner.log" "$TMP/run/progress.csv" 1 0 1 || fail "the run did not train"

"$MONITOR" --run-id "$RUN" --domain "$DOMAIN" --actor-timeout "$TIMEOUT_S" --json \
  > "$TMP/monitor.jsonl" 2> "$TMP/monitor.log" &
MON=$!
PIDS+=("$MON")
all_up() {
  json_check "$TMP/monitor.jsonl" 'd["learner"] and d["learner"]["alive"] and d["learner"]["iteration"] >= 1
    and actors.get(0, {}).get("alive") and actors.get(1, {}).get("alive")
    and d["learner"]["target_env_steps"] == 100000000 and d["learner"]["pid"] > 0
    and d["learner"]["actors_alive"] == 2
    and actors[0]["pid"] > 0 and actors[0]["policy_lag"] is not None'
}
wait_for 30 "the monitor sees the learner and actors 0 and 1 alive" all_up || fail "monitor view"
first_iteration=$(json_value "$TMP/monitor.jsonl" 'd["learner"]["iteration"]')
rising() { json_check "$TMP/monitor.jsonl" "d['learner']['iteration'] > $first_iteration"; }
wait_for 60 "the iteration rises past $first_iteration" rising || fail "the monitor's iteration did not rise"
lines=$(grep -c '^{' "$TMP/monitor.jsonl")
[ "$lines" -ge 2 ] || fail "$lines JSON lines"
python3 -c 'import json,sys; [json.loads(l) for l in open(sys.argv[1])]' "$TMP/monitor.jsonl" \
  || fail "a line of copo_monitor --json is not JSON"

# --once: one snapshot, exit 0, within a few seconds. --wait 10: on a loaded machine (ctest -j2
# beside training runs) discovery alone has taken over 3 s, --once's default wait.
start=$SECONDS
timeout 30 "$MONITOR" --run-id "$RUN" --domain "$DOMAIN" --actor-timeout "$TIMEOUT_S" --once --wait 10 \
  > "$TMP/once.txt" 2> "$TMP/once.log" || fail "copo_monitor --once failed"
[ $((SECONDS - start)) -le 16 ] || fail "--once took $((SECONDS - start)) s"
echo "== copo_monitor --once"; cat "$TMP/once.txt"
grep -q "^learner .* alive" "$TMP/once.txt" || fail "--once: no live learner"
grep -Eq "^ +0 .* alive " "$TMP/once.txt" || fail "--once: actor 0 not alive"
grep -Eq "^ +1 .* alive " "$TMP/once.txt" || fail "--once: actor 1 not alive"

# kill -9 actor 1: gone within the actor timeout (plus a heartbeat period and a monitor tick).
kill -KILL "${ACTOR[1]}"
killed_at=$SECONDS
gone() { json_check "$TMP/monitor.jsonl" 'not actors[1]["alive"] and actors[0]["alive"]'; }
wait_for $((TIMEOUT_S + 2)) "actor 1 shown gone" gone || fail "actor 1 not shown gone in time"
took=$((SECONDS - killed_at))
age=$(json_value "$TMP/monitor.jsonl" 'actors[1]["age_s"]')
python3 -c "import sys; sys.exit(0 if $age > $TIMEOUT_S else 1)" || fail "actor 1 gone after only $age s of silence"
echo "actor 1 shown gone ${took} s after kill -9 (last heard ${age} s before)"

timeout 30 "$MONITOR" --run-id "$RUN" --domain "$DOMAIN" --once --wait 10 --json > "$TMP/once.jsonl" \
  2> "$TMP/once_json.log" || fail "copo_monitor --once --json failed"
[ "$(grep -c . "$TMP/once.jsonl")" = 1 ] || fail "--once --json printed $(grep -c . "$TMP/once.jsonl") lines"
# A monitor started after the kill never heard actor 1: absent, or gone.
json_check "$TMP/once.jsonl" 'd["learner"]["alive"] and d["learner"]["actors_alive"] == 1 and actors[0]["alive"]
    and not actors.get(1, {}).get("alive")' \
  || fail "--once --json view"
echo "== one line of copo_monitor --json"; tail -n 1 "$TMP/monitor.jsonl"

kill -TERM "$MON"
wait "$MON" || fail "copo_monitor did not exit 0 on SIGTERM"
kill -TERM "$LEARNER"
wait "$LEARNER" || fail "the learner did not stop cleanly"
# The monitor published nothing: the learner heard actors 0 and 1 only.
others=$(grep -o "actor [0-9]* up" "$TMP/learner.log" | grep -v -e "actor 0 up" -e "actor 1 up")
[ -z "$others" ] || fail "the learner heard other peers: $others"
max_alive=$(csv_column "$TMP/run/progress.csv" actors_alive | sort -n | tail -n 1)
[ "$max_alive" -le 2 ] || fail "the learner counted $max_alive actors alive"
kill -KILL "${PIDS[@]}" 2> /dev/null
wait 2> /dev/null
PIDS=()

# DDS Security: the monitor identity reads heartbeats, and nothing else.
bash "$ROOT/deploy/security/make_certs.sh" "$TMP/sec" > /dev/null || fail "make_certs.sh failed"
SRUN="monitor-secure-$$"
"$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/srun" --run-id "$SRUN" \
  --domain "$DOMAIN" --secure "$TMP/sec" --steps 100000000 > "$TMP/slearner.log" 2>&1 &
PIDS+=($!)
"$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id 0 --run-id "$SRUN" --domain "$DOMAIN" \
  --secure "$TMP/sec" > "$TMP/sactor.log" 2>&1 &
PIDS+=($!)
train_with_all "$TMP/slearner.log" "$TMP/srun/progress.csv" 1 0 || fail "the secured run did not train"
timeout 30 "$MONITOR" --run-id "$SRUN" --domain "$DOMAIN" --secure "$TMP/sec" --once --wait 10 --json \
  > "$TMP/secure.jsonl" 2> "$TMP/secure_monitor.log" || fail "the secured monitor failed"
json_check "$TMP/secure.jsonl" 'd["learner"]["alive"] and d["learner"]["iteration"] >= 1 and actors[0]["alive"]' \
  || fail "the monitor identity did not read the heartbeats"
timeout 30 "$MONITOR" --run-id "$SRUN" --domain "$DOMAIN" --once --json > "$TMP/open.jsonl" \
  2> "$TMP/open_monitor.log" || fail "the monitor without credentials failed"
json_check "$TMP/open.jsonl" 'd["learner"] is None and not d["actors"]' \
  || fail "a monitor without credentials heard the secured run"
timeout 60 "$BUILD/tests/copo_inject" --config "$TMP/small.pbtxt" --run-id "$SRUN" --domain "$DOMAIN" \
  --probe 2 --secure "$TMP/sec" --secure-role monitor > "$TMP/probe.json" 2> "$TMP/probe.log" \
  && fail "a policy reader with the monitor identity was created"
grep -q "cannot create a reader on copo_policy" "$TMP/probe.log" \
  || fail "the monitor identity's policy reader was not refused by permissions"
kill -TERM "${PIDS[@]}" 2> /dev/null
wait 2> /dev/null
PIDS=()
shm_as_found "$TMP/shm_before" "$DOMAIN" || fail "/dev/shm not left as found"
echo "monitor test passed: learner and 2 actors seen, iteration rose, killed actor gone in ${took} s; secure monitor reads heartbeats only; /dev/shm left as found"
