#!/usr/bin/env bash
# A single-host run is closed to the network. While deploy/train.sh trains:
#   - every UDP and TCP socket of its learner and actors is bound to loopback (127.0.0.1, or the
#     discovery multicast group, which is then joined on lo alone), per `ss`;
#   - a participant in another network namespace, pointed at this host's address with --peers,
#     discovers nothing: it reads no policy and matches no fragment reader.
# The control: a learner started with --interface any is found by the same probe (so the probe
# would see an open run). The namespace part needs root; without it that part is SKIPPED.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
TAG="q$$" NS="q$$n"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
  ip netns del "$NS" 2>/dev/null
  ip link del "${TAG}h" 2>/dev/null
  rm -rf "$TMP"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log "$TMP"/run/*.log "$TMP"/*.json; do [ -f "$f" ] && { echo "== $f"; tail -15 "$f"; }; done; exit 1; }
command -v ss > /dev/null || fail "ss (iproute2) not installed"
small_config "$TMP/small.pbtxt"
DOMAIN=$((20 + $$ % 20))
GROUP_HEX=0100FFEF  # 239.255.0.1 in /proc/net/igmp
igmp_devices() { awk -v g="$GROUP_HEX" '/^[0-9]/ {dev=$2} $1 == g {print dev}' /proc/net/igmp | sort -u; }
BEFORE="$(igmp_devices | tr '\n' ' ')"

bash "$ROOT/deploy/train.sh" --config "$TMP/small.pbtxt" --run-dir "$TMP/run" --domain "$DOMAIN" \
  --steps 100000000 > "$TMP/train.log" 2>&1 &
TRAIN=$!
PIDS+=("$TRAIN")
wait_for 60 "the run id" test -s "$TMP/run/run_id" || fail "train.sh wrote no run id"
RUN="$(cat "$TMP/run/run_id")"
train_with_all "$TMP/run/learner.log" "$TMP/run/progress.csv" 2 0 1 || fail "the local run did not train"

# Every socket of the run's processes, by pid.
RUN_PIDS=$(pgrep -f -- "--run-id $RUN" | tr '\n' ' ')
[ "$(echo $RUN_PIDS | wc -w)" -ge 3 ] || fail "expected a learner and 2 actors of run $RUN, found pids '$RUN_PIDS'"
ss -uanpH > "$TMP/ss_udp.txt"
ss -tanpH > "$TMP/ss_tcp.txt"
n=0
for p in $RUN_PIDS; do
  while read -r line; do
    local_addr=$(echo "$line" | awk '{print $4}')
    case "$local_addr" in
      127.0.0.1:*|239.255.0.1:*) n=$((n + 1)) ;;
      *) fail "process $p of the local run has a socket on $local_addr: $line" ;;
    esac
  done < <(cat "$TMP/ss_udp.txt" "$TMP/ss_tcp.txt" | grep "pid=$p,")
done
[ "$n" -ge 6 ] || fail "only $n loopback sockets seen for the run's processes (ss sees no pids?)"
for dev in $(igmp_devices); do
  case " $BEFORE lo " in
    *" $dev "*) ;;
    *) fail "the discovery multicast group was joined on $dev during a local run" ;;
  esac
done
echo "ss: the learner and 2 actors hold $n sockets, every one on loopback"

probe() {  # probe NAME RUN DOMAIN: copo_inject --probe from the other namespace into $TMP/NAME.json
  timeout 60 ip netns exec "$NS" "$BUILD/tests/copo_inject" --config "$TMP/small.pbtxt" --run-id "$2" \
    --domain "$3" --transport udp --peers 10.234.$((DOMAIN)).1 --probe 5 > "$TMP/$1.json" 2> "$TMP/$1.log" \
    || fail "probe $1 failed"
}
if ! ip netns add "$NS" 2> "$TMP/netns.err"; then
  kill -TERM "$TRAIN"; wait "$TRAIN"
  echo "SKIPPED (namespace part): cannot create network namespaces here ($(cat "$TMP/netns.err")); the ss part passed"
  exit 77
fi
ip link add "${TAG}h" type veth peer name "${TAG}n" || fail "veth"
ip link set "${TAG}n" netns "$NS"
ip addr add "10.234.$DOMAIN.1/24" dev "${TAG}h"
ip link set "${TAG}h" up
ip -n "$NS" addr add "10.234.$DOMAIN.2/24" dev "${TAG}n"
ip -n "$NS" link set "${TAG}n" up
ip -n "$NS" link set lo up
ip netns exec "$NS" ip route get "10.234.$DOMAIN.1" | grep -q "dev ${TAG}n" || fail "the namespace has no route to this host"

probe closed "$RUN" "$DOMAIN"
[ "$(json_field "$TMP/closed.json" policies_received)" = 0 ] || fail "a participant in another namespace read the local run's policies"
[ "$(json_field "$TMP/closed.json" fragment_readers_matched)" = 0 ] || fail "a participant in another namespace matched the local run's learner"

# The control: the same kind of learner, asked to listen on every interface, is found.
D2=$((DOMAIN + 20)) RUN2="open-$$"
"$BUILD/learner/copo_learner" --config "$TMP/small.pbtxt" --run-dir "$TMP/run2" --run-id "$RUN2" \
  --domain "$D2" --interface any --steps 100000000 > "$TMP/open_learner.log" 2>&1 &
PIDS+=($!)
probe open "$RUN2" "$D2"
[ "$(json_field "$TMP/open.json" policies_received)" -gt 0 ] || fail "control: the probe did not find a learner started with --interface any"

rows=$(($(wc -l < "$TMP/run/progress.csv") - 1))
wait_for 60 "1 more iteration after the probes" rows_at_least "$TMP/run/progress.csv" $((rows + 1)) || fail "the local run stopped"
echo "closed local test passed: loopback sockets only; another namespace found nothing, and found the --interface any control"
