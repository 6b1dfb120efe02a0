#!/usr/bin/env bash
# Local distributed training: one copo_learner and N copo_actor processes on this machine, over
# Fast DDS on loopback / shared memory, in a partition of their own (the run id). Shows the
# learner's progress; Ctrl-C stops everything (the learner writes its final checkpoint).
# Usage: deploy/train.sh [--scene S] [--algo A] [--actors N] [--steps N] [--config FILE]
#                        [--run-dir DIR] [--domain D] [--set key=value ...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${COPO_BUILD_DIR:-$ROOT/build}"
SCENE=intersection ALGO=copo ACTORS=2 STEPS="" CONFIG="" RUN_DIR="" DOMAIN=0 FRAGMENT=200
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --scene) SCENE="$2"; shift 2 ;;
    --algo) ALGO="$2"; shift 2 ;;
    --actors) ACTORS="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --config) CONFIG="$2"; shift 2 ;;
    --run-dir) RUN_DIR="$2"; shift 2 ;;
    --domain) DOMAIN="$2"; shift 2 ;;
    --fragment-length) FRAGMENT="$2"; shift 2 ;;
    --set) EXTRA+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "train.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$ACTORS" in ''|*[!0-9]*) echo "train.sh: --actors needs a number, got '$ACTORS'" >&2; exit 2 ;; esac
[ -x "$BUILD/learner/copo_learner" ] && [ -x "$BUILD/actor/copo_actor" ] || bash "$ROOT/deploy/build.sh"
CONFIG="${CONFIG:-$ROOT/deploy/configs/${SCENE}_${ALGO}.pbtxt}"
[ -f "$CONFIG" ] || { echo "train.sh: no config $CONFIG (scene '$SCENE', algorithm '$ALGO')" >&2; exit 2; }
RUN_ID="run-$(date +%Y%m%d-%H%M%S)-$$"
RUN_DIR="${RUN_DIR:-$ROOT/runs/$RUN_ID}"
mkdir -p "$RUN_DIR"
# Scene overrides go into a derived config so that learner and actors agree on them.
if [ ${#EXTRA[@]} -gt 0 ]; then
  DERIVED="$RUN_DIR/config.pbtxt"
  python3 - "$CONFIG" "$DERIVED" "${EXTRA[@]}" <<'PY'
import re, sys
src, dst, sets = sys.argv[1], sys.argv[2], sys.argv[3:]
text = open(src).read()
for kv in sets:
    k, v = kv.split("=", 1)
    if k == "num_agents":
        text = re.sub(r"scene \{([^}]*)\}", lambda m: "scene {" + re.sub(r"\s*num_agents:\s*\d+", "", m.group(1)) + " num_agents: " + v + " }", text)
    else:
        text += "\n" + k + ": " + v + "\n"
open(dst, "w").write(text)
PY
  CONFIG="$DERIVED"
fi
LEARNER_ARGS=(--config "$CONFIG" --run-dir "$RUN_DIR" --run-id "$RUN_ID" --domain "$DOMAIN")
[ -n "$STEPS" ] && LEARNER_ARGS+=(--steps "$STEPS")
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM
"$BUILD/learner/copo_learner" "${LEARNER_ARGS[@]}" 2>&1 | tee "$RUN_DIR/learner.log" &
LEARNER=$!
for ((k = 0; k < ACTORS; k++)); do
  "$BUILD/actor/copo_actor" --config "$CONFIG" --actor-id "$k" --run-id "$RUN_ID" --domain "$DOMAIN" \
    --fragment-length "$FRAGMENT" --learner-timeout 10 > "$RUN_DIR/actor$k.log" 2>&1 &
  PIDS+=($!)
done
wait "$LEARNER"
echo "run directory: $RUN_DIR (progress.csv, checkpoint.bin, logs)" >&2
