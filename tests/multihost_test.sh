#!/usr/bin/env bash
# Several hosts without multicast: the learner, a Fast DDS discovery server and two actors live
# in four network namespaces ("hosts") on three subnets joined by a router namespace, UDP only
# (shared memory would bypass the network). Multicast is not routed, so discovery can only go
# through the server. The run must train 3 iterations on fragments of both actors. Then the
# same hosts run deploy/learner.sh and deploy/actors.sh with neither --secure nor --insecure:
# secured by default, discovering through --peers; an uncredentialed participant on an actor
# host matches nothing. Skipped (exit 77) when namespaces cannot be created here, never passed.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TAG="c$$"
NS_R="${TAG}r" NS_L="${TAG}l" NS_A="${TAG}a" NS_B="${TAG}b"
TMP="$(mktemp -d)"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  [ -n "${DISCOVERY:-}" ] && kill -INT -- "-$DISCOVERY" 2>/dev/null
  wait 2>/dev/null
  for ns in "$NS_R" "$NS_L" "$NS_A" "$NS_B"; do ip netns del "$ns" 2>/dev/null; done
  rm -rf "$TMP"
}
trap cleanup EXIT
if ! command -v ip > /dev/null || ! ip netns add "$NS_R" 2> "$TMP/netns.err"; then
  echo "SKIPPED: cannot create network namespaces here ($(cat "$TMP/netns.err" 2>/dev/null))"
  exit 77
fi
command -v fastdds > /dev/null || { echo "FAIL: fastdds (fastdds-tools) not installed"; exit 1; }
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log "$TMP"/run2/*.log "$TMP"/actors2/*.log; do [ -f "$f" ] || continue; echo "== $f"; tail -20 "$f"; done; exit 1; }
# Subnet 10.231.N.0/24 per leaf: router .1, leaf .2.
n=0
for ns in "$NS_L" "$NS_A" "$NS_B"; do
  n=$((n + 1))
  ip netns add "$ns" || fail "ip netns add $ns"
  ip link add "${TAG}h$n" type veth peer name "${TAG}g$n" || fail "veth $n"
  ip link set "${TAG}h$n" netns "$ns"
  ip link set "${TAG}g$n" netns "$NS_R"
  ip -n "$ns" addr add "10.231.$n.2/24" dev "${TAG}h$n"
  ip -n "$ns" link set "${TAG}h$n" up
  ip -n "$ns" link set lo up
  ip -n "$ns" route add default via "10.231.$n.1"
  ip -n "$NS_R" addr add "10.231.$n.1/24" dev "${TAG}g$n"
  ip -n "$NS_R" link set "${TAG}g$n" up
done
ip -n "$NS_R" link set lo up
ip netns exec "$NS_R" sysctl -qw net.ipv4.ip_forward=1 || fail "ip_forward in the router"
ip -n "$NS_A" route get 10.231.1.2 | grep -q "via 10.231.2.1" || fail "no route from an actor host to the learner host through the router"

small_config "$TMP/small.pbtxt"
SERVER=10.231.1.2:11811 RUN="mh-$$"
# The server runs as a wrapper plus a child: its own process group, stopped with SIGINT.
setsid ip netns exec "$NS_L" fastdds discovery -i 0 -l 10.231.1.2 -p 11811 > "$TMP/discovery.log" 2>&1 &
DISCOVERY=$!
ip netns exec "$NS_L" "$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" \
  --run-id "$RUN" --transport udp --discovery-server "$SERVER" > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
k=0
for ns in "$NS_A" "$NS_B"; do
  ip netns exec "$ns" "$BUILD/actor/copo_actor" --config "$TMP/small.pbtxt" --actor-id $k --run-id "$RUN" \
    --transport udp --discovery-server "$SERVER" --fragment-length 50 --learner-timeout 60 > "$TMP/actor$k.log" 2>&1 &
  PIDS+=($!)
  k=$((k + 1))
done
train_with_all "$TMP/learner.log" "$TMP/run/progress.csv" 3 0 1 || fail "no training with both actors"
kill -TERM "$LEARNER"
wait "$LEARNER" || fail "learner failed"
for k in 0 1; do
  n=$(sed -n "s/.*actor $k: \([0-9]*\) fragments trained on.*/\1/p" "$TMP/learner.log")
  [ "${n:-0}" -gt 0 ] || fail "no fragment of actor $k (in its own namespace) was trained on"
done
echo "phase 1 passed: learner, discovery server and 2 actors in separate namespaces behind a router"

# Phase 2: deploy/learner.sh and deploy/actors.sh are secured by default. No --secure, no
# --insecure: the learner's host makes the material ($COPO_SECURE_DIR here, instead of
# deploy/security/run) and the actor hosts use the copy; discovery through --peers.
export COPO_SECURE_DIR="$TMP/sec"
out=$(bash "$ROOT/deploy/actors.sh" --config "$TMP/small.pbtxt" --run-id x --peers 10.231.1.2 2>&1) \
  && fail "actors.sh started without security material"
echo "$out" | grep -q "no DDS Security material in $TMP/sec" || fail "actors.sh did not name the missing material: $out"
out=$(bash "$ROOT/deploy/discovery.sh" 2>&1) && fail "discovery.sh started without --insecure"
echo "$out" | grep -q "cannot secure a discovery server" || fail "discovery.sh did not say why: $out"
RUN2="mhs-$$"
# --steps: the learner must still be broadcasting during the probes below (killed at the end);
# the config's 100 k env steps can run out before them with a fast update.
ip netns exec "$NS_L" bash "$ROOT/deploy/learner.sh" --config "$TMP/small.pbtxt" --run-id "$RUN2" \
  --run-dir "$TMP/run2" --transport udp --steps 100000000 > "$TMP/learner2.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
wait_for 60 "the learner's security material" test -s "$TMP/sec/permissions_actor.smime" || fail "learner.sh made no material"
k=0
for ns in "$NS_A" "$NS_B"; do
  ip netns exec "$ns" bash "$ROOT/deploy/actors.sh" --config "$TMP/small.pbtxt" --run-id "$RUN2" --count 1 \
    --first-id $k --log-dir "$TMP/actors2" --transport udp --peers 10.231.1.2 --fragment-length 50 \
    --learner-timeout 60 > "$TMP/actors2_$k.log" 2>&1 &
  PIDS+=($!)
  k=$((k + 1))
done
train_with_all "$TMP/run2/learner.log" "$TMP/run2/progress.csv" 2 0 1 || fail "the secured multi-host run did not train"
grep -q -- "--secure <a copy of $TMP/sec>" "$TMP/learner2.log" || fail "learner.sh did not print the secured actors' command"
# An uncredentialed participant on the actor hosts' subnet, pointed at the learner, matches nothing.
timeout 60 ip netns exec "$NS_B" "$BUILD/tests/copo_inject" --config "$TMP/small.pbtxt" --run-id "$RUN2" \
  --transport udp --peers 10.231.1.2 --probe 5 > "$TMP/probe.json" 2> "$TMP/probe.log" || fail "the probe failed"
[ "$(json_field "$TMP/probe.json" policies_received)" = 0 ] || fail "an uncredentialed participant read the secured run's policies"
[ "$(json_field "$TMP/probe.json" fragment_readers_matched)" = 0 ] || fail "an uncredentialed participant matched the learner"
# The control: with the actor identity, the same probe reads policies. Its window is longer: the
# secured handshake across the router can take seconds on a loaded machine (it once read nothing
# in 5 s with the CI's other test beside it).
timeout 60 ip netns exec "$NS_B" "$BUILD/tests/copo_inject" --config "$TMP/small.pbtxt" --run-id "$RUN2" \
  --transport udp --peers 10.231.1.2 --secure "$TMP/sec" --probe 15 > "$TMP/probe_actor.json" 2> "$TMP/probe_actor.log" \
  || fail "the control probe failed"
[ "$(json_field "$TMP/probe_actor.json" policies_received)" -gt 0 ] || fail "control: the actor identity read no policy across hosts"
kill -TERM "$LEARNER"
wait "$LEARNER" || fail "the secured learner failed"
for k in 0 1; do
  n=$(sed -n "s/.*actor $k: \([0-9]*\) fragments trained on.*/\1/p" "$TMP/run2/learner.log")
  [ "${n:-0}" -gt 0 ] || fail "secured: no fragment of actor $k was trained on"
done
echo "multi-host test passed: discovery server (insecure) and peers (secured by default, uncredentialed probe matched nothing)"
