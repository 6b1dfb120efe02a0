#!/usr/bin/env bash
# The learner of a run spread over several machines. Every host must use the same config file
# (learner and actors compare its digest) and the same run id. Prints the actors' command line.
# Usage: deploy/learner.sh --config FILE --run-id ID [--run-dir DIR]
#          (--discovery-server IP:PORT | --peers IP,IP...) [other copo_learner flags]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${COPO_BUILD_DIR:-$ROOT/build}"
CONFIG="" RUN_ID="" RUN_DIR="" ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --config) CONFIG="${2:?--config needs a file}"; shift 2 ;;
    --run-id) RUN_ID="${2:?--run-id needs a value}"; shift 2 ;;
    --run-dir) RUN_DIR="${2:?--run-dir needs a directory}"; shift 2 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
[ -n "$CONFIG" ] && [ -f "$CONFIG" ] || { echo "learner.sh: --config FILE is required (got '$CONFIG')" >&2; exit 2; }
[ -n "$RUN_ID" ] || { echo "learner.sh: --run-id is required (the actors use the same)" >&2; exit 2; }
[ -x "$BUILD/learner/copo_learner" ] || bash "$ROOT/deploy/build.sh"
RUN_DIR="${RUN_DIR:-$ROOT/runs/$RUN_ID}"
mkdir -p "$RUN_DIR"
cp "$CONFIG" "$RUN_DIR/config.pbtxt" 2>/dev/null || true
echo "$RUN_ID" > "$RUN_DIR/run_id"
echo "actors: deploy/actors.sh --config <the same file> --run-id $RUN_ID --count N ${ARGS[*]}" >&2
exec "$BUILD/learner/copo_learner" --config "$CONFIG" --run-id "$RUN_ID" --run-dir "$RUN_DIR" "${ARGS[@]}" \
  > >(tee -a "$RUN_DIR/learner.log") 2>&1
