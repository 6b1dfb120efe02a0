#!/usr/bin/env bash
# The learner of a run spread over several machines. Every host must use the same config file
# (learner and actors compare its digest) and the same run id. Prints the actors' command line.
# Secured by default (DDS Security): the material is made in deploy/security/run (or --secure
# DIR) when missing; copy that directory to every actor host. --insecure turns security off.
# Usage: deploy/learner.sh --config FILE --run-id ID [--run-dir DIR] [--secure DIR | --insecure]
#          (--peers IP,IP... | --discovery-server IP:PORT with --insecure) [--transport udp]
#          [--interface IP] [other copo_learner flags]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
CONFIG="" RUN_ID="" RUN_DIR="" ARGS=() SECURE_DIR="" INSECURE=0 DISCOVERY=0
while [ $# -gt 0 ]; do
  case "$1" in
    --config) CONFIG="${2:?--config needs a file}"; shift 2 ;;
    --run-id) RUN_ID="${2:?--run-id needs a value}"; shift 2 ;;
    --run-dir) RUN_DIR="${2:?--run-dir needs a directory}"; shift 2 ;;
    --secure) SECURE_DIR="${2:?--secure needs a directory}"; shift 2 ;;
    --insecure) INSECURE=1; shift ;;
    --discovery-server) DISCOVERY=1; ARGS+=("$1" "${2:?--discovery-server needs IP:PORT}"); shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
[ -n "$CONFIG" ] && [ -f "$CONFIG" ] || { echo "learner.sh: --config FILE is required (got '$CONFIG')" >&2; exit 2; }
[ -n "$RUN_ID" ] || { echo "learner.sh: --run-id is required (the actors use the same)" >&2; exit 2; }
source "$ROOT/deploy/secure_default.sh"
secure_default learner.sh "$INSECURE" "$SECURE_DIR" 1 "$DISCOVERY"
# Across hosts: every interface unless one is named (copo_learner / copo_actor alone default to
# loopback when no peers are given, which no other host could reach).
case " ${ARGS[*]} " in *" --interface "*) ;; *) ARGS+=(--interface any) ;; esac
[ -x "$BUILD/learner/copo_learner" ] || bash "$ROOT/deploy/build.sh"
RUN_DIR="${RUN_DIR:-$ROOT/runs/$RUN_ID}"
mkdir -p "$RUN_DIR"
cp "$CONFIG" "$RUN_DIR/config.pbtxt" 2>/dev/null || true
echo "$RUN_ID" > "$RUN_DIR/run_id"
ACTOR_SECURITY="--insecure"
[ ${#SECURE_ARGS[@]} -gt 0 ] && ACTOR_SECURITY="--secure <a copy of ${SECURE_ARGS[1]}>"
echo "actors: deploy/actors.sh --config <the same file> --run-id $RUN_ID --count N $ACTOR_SECURITY ${ARGS[*]}" >&2
exec "$BUILD/learner/copo_learner" --config "$CONFIG" --run-id "$RUN_ID" --run-dir "$RUN_DIR" "${SECURE_ARGS[@]}" "${ARGS[@]}" \
  > >(tee -a "$RUN_DIR/learner.log") 2>&1
