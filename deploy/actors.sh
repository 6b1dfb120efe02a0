#!/usr/bin/env bash
# N simulator actors on this machine for a run whose learner may be elsewhere. Actor ids must be
# unique across hosts: give each host its own --first-id. They wait for the learner, pause while
# it is silent, and exit when it ends the run; Ctrl-C stops them.
# Secured by default: the DDS Security material the learner's host made (deploy/security/run, or
# --secure DIR) must be here; --insecure turns security off.
# Usage: deploy/actors.sh --config FILE --run-id ID [--count N] [--first-id K] [--log-dir DIR]
#          [--secure DIR | --insecure] (--peers IP,IP... | --discovery-server IP:PORT with
#          --insecure) [--transport udp] [--interface IP] [other copo_actor flags]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
CONFIG="" RUN_ID="" COUNT=2 FIRST=0 LOG_DIR="" ARGS=() SECURE_DIR="" INSECURE=0 DISCOVERY=0
while [ $# -gt 0 ]; do
  case "$1" in
    --config) CONFIG="${2:?--config needs a file}"; shift 2 ;;
    --run-id) RUN_ID="${2:?--run-id needs a value}"; shift 2 ;;
    --count) COUNT="${2:?--count needs a number}"; shift 2 ;;
    --first-id) FIRST="${2:?--first-id needs a number}"; shift 2 ;;
    --log-dir) LOG_DIR="${2:?--log-dir needs a directory}"; shift 2 ;;
    --secure) SECURE_DIR="${2:?--secure needs a directory}"; shift 2 ;;
    --insecure) INSECURE=1; shift ;;
    --discovery-server) DISCOVERY=1; ARGS+=("$1" "${2:?--discovery-server needs IP:PORT}"); shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
[ -n "$CONFIG" ] && [ -f "$CONFIG" ] || { echo "actors.sh: --config FILE is required (got '$CONFIG')" >&2; exit 2; }
[ -n "$RUN_ID" ] || { echo "actors.sh: --run-id is required (the learner's)" >&2; exit 2; }
for v in "--count:$COUNT" "--first-id:$FIRST"; do
  case "${v#*:}" in ''|*[!0-9]*) echo "actors.sh: ${v%%:*} needs a whole number, got '${v#*:}'" >&2; exit 2 ;; esac
done
[ "$COUNT" -ge 1 ] || { echo "actors.sh: --count must be at least 1" >&2; exit 2; }
source "$ROOT/deploy/secure_default.sh"
secure_default actors.sh "$INSECURE" "$SECURE_DIR" 0 "$DISCOVERY"
# Across hosts: every interface unless one is named (copo_learner / copo_actor alone default to
# loopback when no peers are given, which no other host could reach).
case " ${ARGS[*]} " in *" --interface "*) ;; *) ARGS+=(--interface any) ;; esac
[ -x "$BUILD/actor/copo_actor" ] || bash "$ROOT/deploy/build.sh"
LOG_DIR="${LOG_DIR:-$ROOT/runs/$RUN_ID}"
mkdir -p "$LOG_DIR"
PIDS=()
trap 'for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done' INT TERM
for ((k = FIRST; k < FIRST + COUNT; k++)); do
  "$BUILD/actor/copo_actor" --config "$CONFIG" --run-id "$RUN_ID" --actor-id "$k" "${SECURE_ARGS[@]}" "${ARGS[@]}" \
    >> "$LOG_DIR/actor$k.log" 2>&1 &
  PIDS+=($!)
done
echo "actors $FIRST..$((FIRST + COUNT - 1)) of run $RUN_ID started; logs in $LOG_DIR" >&2
status=0
for p in "${PIDS[@]}"; do wait "$p" || status=$?; done
exit "$status"
