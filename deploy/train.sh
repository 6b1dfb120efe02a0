#!/usr/bin/env bash
# Local distributed training: one copo_learner and N copo_actor processes on this machine, over
# Fast DDS on loopback / shared memory, in a partition of their own (the run id). Builds first if
# needed, shows the learner's progress, and leaves the run directory (config, progress.csv,
# checkpoint.bin, logs) under runs/. Ctrl-C stops everything; the learner writes its checkpoint.
# Usage: deploy/train.sh [--scene S] [--algo A] [--actors N] [--steps N] [--config FILE]
#          [--run-dir DIR] [--resume RUN_DIR] [--sync] [--max-policy-lag K] [--domain D]
#          [--fragment-length N] [--scenes-per-actor N] [--seed N] [--secure DIR]
#          [--snapshot-every N] [--learner-threads N] [--transport T] [--set key=value ...]
#   --scene      roundabout | intersection (default) | tollgate | bottleneck | parking_lot
#   --algo       copo (default) | ipo | copo_fixed_lcf | mfpo | cl | ccppo
#   --sync       max_policy_lag 0: strictly on-policy, reproducible from the seed
#   --resume     continue RUN_DIR from its last checkpoint (same config, same run id)
#   --secure     DDS Security with the material in DIR (made by deploy/security/make_certs.sh
#                DIR when DIR does not exist yet): authenticated, access-controlled, encrypted
#   --transport  shm,udp (default) | udp | shm: UDP stays on loopback (127.0.0.1) either way
#   --snapshot-every  keep a copy of the checkpoint every N env steps in RUN_DIR/snapshots/
#   --learner-threads threads of the learner's matrix products (default: the cores not taken by
#                the actors, at least 1; a synchronous run reproduces for the same count)
#   --set        a config field: scene (num_agents=20, lidar_range=30, reward.success_reward=5)
#                or top-level (seed=3, lr=1e-4); keys as in common/proto/experiment.proto
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
SCENE=intersection ALGO=copo ACTORS=2 STEPS="" CONFIG="" RUN_DIR="" DOMAIN=0 FRAGMENT=0
RESUME="" LAG=4 SCENES=0 SNAPSHOT=0 EXTRA=() SECURE=() LEARNER_THREADS=0 TRANSPORT=shm,udp
need() { [ $# -ge 2 ] && [ -n "$2" ] || { echo "train.sh: $1 needs a value" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --scene) need "$@"; SCENE="$2"; shift 2 ;;
    --algo) need "$@"; ALGO="$2"; shift 2 ;;
    --actors) need "$@"; ACTORS="$2"; shift 2 ;;
    --steps) need "$@"; STEPS="$2"; shift 2 ;;
    --config) need "$@"; CONFIG="$2"; shift 2 ;;
    --run-dir) need "$@"; RUN_DIR="$2"; shift 2 ;;
    --resume) need "$@"; RESUME="$2"; shift 2 ;;
    --domain) need "$@"; DOMAIN="$2"; shift 2 ;;
    --fragment-length) need "$@"; FRAGMENT="$2"; shift 2 ;;
    --scenes-per-actor) need "$@"; SCENES="$2"; shift 2 ;;
    --snapshot-every) need "$@"; SNAPSHOT="$2"; shift 2 ;;
    --learner-threads) need "$@"; LEARNER_THREADS="$2"; shift 2 ;;
    --sync) LAG=0; shift ;;
    --max-policy-lag) need "$@"; LAG="$2"; shift 2 ;;
    --seed) need "$@"; EXTRA+=("seed=$2"); shift 2 ;;
    --set) need "$@"; EXTRA+=("$2"); shift 2 ;;
    --secure) need "$@"; SECURE=(--secure "$2"); shift 2 ;;
    --transport) need "$@"; TRANSPORT="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "train.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in "--actors:$ACTORS" "--fragment-length:$FRAGMENT" "--domain:$DOMAIN" "--max-policy-lag:$LAG" \
         "--scenes-per-actor:$SCENES" "--snapshot-every:$SNAPSHOT" "--learner-threads:$LEARNER_THREADS" \
         ${STEPS:+"--steps:$STEPS"}; do
  case "${v#*:}" in ''|*[!0-9]*) echo "train.sh: ${v%%:*} needs a whole number, got '${v#*:}'" >&2; exit 2 ;; esac
done
[ "$ACTORS" -ge 1 ] || { echo "train.sh: --actors must be at least 1" >&2; exit 2; }
case "$TRANSPORT" in shm,udp|udp,shm|udp|shm) ;; *) echo "train.sh: --transport '$TRANSPORT' is not shm,udp | udp | shm" >&2; exit 2 ;; esac
[ -x "$BUILD/learner/copo_learner" ] && [ -x "$BUILD/actor/copo_actor" ] && [ -x "$BUILD/learner/copo_train" ] || bash "$ROOT/deploy/build.sh"
if [ ${#SECURE[@]} -gt 0 ] && [ ! -e "${SECURE[1]}" ]; then
  bash "$ROOT/deploy/security/make_certs.sh" "${SECURE[1]}" >&2
fi

LEARNER_ARGS=()
if [ -n "$RESUME" ]; then
  # Resume: the run directory holds its config, its run id and its last checkpoint.
  RUN_DIR="$(cd "$RESUME" 2>/dev/null && pwd)" || { echo "train.sh: no run directory $RESUME" >&2; exit 2; }
  for f in config.pbtxt checkpoint.bin run_id; do
    [ -f "$RUN_DIR/$f" ] || { echo "train.sh: $RUN_DIR/$f is missing: not a run directory of train.sh" >&2; exit 2; }
  done
  [ -z "$CONFIG" ] && [ ${#EXTRA[@]} -eq 0 ] || { echo "train.sh: --resume takes the run's own config; drop --config / --set" >&2; exit 2; }
  CONFIG="$RUN_DIR/config.pbtxt"
  RUN_ID="$(cat "$RUN_DIR/run_id")"
  LEARNER_ARGS+=(--resume "$RUN_DIR/checkpoint.bin")
else
  CONFIG="${CONFIG:-$ROOT/deploy/configs/${SCENE}_${ALGO}.pbtxt}"
  [ -f "$CONFIG" ] || { echo "train.sh: no config $CONFIG (scene '$SCENE', algorithm '$ALGO')" >&2; exit 2; }
  RUN_ID="run-$(date +%Y%m%d-%H%M%S)-$$"
  RUN_DIR="${RUN_DIR:-$ROOT/runs/$RUN_ID}"
  mkdir -p "$RUN_DIR"
  echo "$RUN_ID" > "$RUN_DIR/run_id"
  # The run's config (the file with every --set, checked against the schema by copo_train) is
  # kept in the run directory: learner and actors read the same file (they compare its digest),
  # and --resume reads it again.
  SETS=()
  for kv in "${EXTRA[@]}"; do SETS+=(--set "$kv"); done
  "$BUILD/learner/copo_train" --config "$CONFIG" "${SETS[@]}" --write-config "$RUN_DIR/config.pbtxt" \
    || { echo "train.sh: the config $CONFIG with the given --set does not check (above)" >&2; exit 2; }
  CONFIG="$RUN_DIR/config.pbtxt"
fi
LEARNER_ARGS+=(--config "$CONFIG" --run-dir "$RUN_DIR" --run-id "$RUN_ID" --domain "$DOMAIN" --max-policy-lag "$LAG" --transport "$TRANSPORT" "${SECURE[@]}")
[ "$LAG" -eq 0 ] && LEARNER_ARGS+=(--sync-actors "$ACTORS")
[ -n "$STEPS" ] && LEARNER_ARGS+=(--steps "$STEPS")
[ "$SNAPSHOT" -gt 0 ] && LEARNER_ARGS+=(--snapshot-every "$SNAPSHOT")
# The learner's threads for its products: the cores the actors leave (an oversubscribed OpenMP
# team waits on its slowest thread), at least one. They are shared by the update's tasks
# (update_threads, default 2: the second task's thread sleeps while the learner waits, so beside
# the actors it takes only the update's share of a core).
if [ "$LEARNER_THREADS" -eq 0 ]; then
  LEARNER_THREADS=$(( $(nproc) - ACTORS ))
  [ "$LEARNER_THREADS" -ge 1 ] || LEARNER_THREADS=1
fi
LEARNER_ARGS+=(--threads "$LEARNER_THREADS")

PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM
echo "run $RUN_ID: $ACTORS actor(s), the learner's products on $LEARNER_THREADS thread(s) shared by its update's tasks (its log says how many; $(nproc) cores), logs in $RUN_DIR" >&2
"$BUILD/learner/copo_learner" "${LEARNER_ARGS[@]}" > >(tee -a "$RUN_DIR/learner.log") 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
for ((k = 0; k < ACTORS; k++)); do
  "$BUILD/actor/copo_actor" --config "$CONFIG" --actor-id "$k" --run-id "$RUN_ID" --domain "$DOMAIN" \
    --fragment-length "$FRAGMENT" --scenes "$SCENES" --learner-timeout 60 --transport "$TRANSPORT" "${SECURE[@]}" >> "$RUN_DIR/actor$k.log" 2>&1 &
  PIDS+=($!)
done
status=0
wait "$LEARNER" || status=$?
# The actors exit on the learner's end-of-run heartbeat; wait for them before reporting.
for p in "${PIDS[@]:1}"; do wait "$p" 2>/dev/null || true; done
PIDS=()
echo "run directory: $RUN_DIR (progress.csv, checkpoint.bin, logs)" >&2
exit "$status"
