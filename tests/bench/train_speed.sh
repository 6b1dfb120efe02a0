#!/usr/bin/env bash
# End-to-end training speed: CoPO on the Intersection (30 agents, the paper preset) with the
# distributed runtime on this machine (deploy/train.sh: one learner, N actors, asynchronous).
# Prints one JSON object: env steps/s over the run after its first iteration (discovery and
# start-up excluded), the mean update seconds, the actors' sampling seconds per batch (from their
# heartbeats' busy fraction), the share of the learner's wall-clock spent waiting for fragments,
# the learner's precision and oneDNN ISA, and the CPU model.
# Usage: tests/bench/train_speed.sh [--steps N] [--actors N] [--learner-threads N]
#          [--precision auto|fp32|bf16] [--matmul onednn|eigen] [--set key=value ...] [--json]
#   --set  a config override passed to deploy/train.sh (e.g. num_envs=1 for another layout)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
STEPS=51200 ACTORS=1 THREADS=0 PRECISION=auto MATMUL=onednn SETS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) STEPS="$2"; shift 2 ;;
    --actors) ACTORS="$2"; shift 2 ;;
    --learner-threads) THREADS="$2"; shift 2 ;;
    --precision) PRECISION="$2"; shift 2 ;;
    --matmul) MATMUL="$2"; shift 2 ;;
    --set) SETS+=(--set "$2"); shift 2 ;;
    --json) shift ;;  # the output is JSON either way
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "train_speed.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
DOMAIN=$((30 + $$ % 50))
bash "$ROOT/deploy/train.sh" --scene intersection --algo copo --actors "$ACTORS" --steps "$STEPS" \
  --learner-threads "$THREADS" --domain "$DOMAIN" --run-dir "$TMP/run" \
  --set "precision=\"$PRECISION\"" --set "matmul=\"$MATMUL\"" "${SETS[@]}" > "$TMP/out.log" 2>&1 \
  || { tail -20 "$TMP/out.log" >&2; echo "train_speed.sh: the training run failed" >&2; exit 1; }
matmuls="$(grep -o 'learner matmuls: .*' "$TMP/run/learner.log" | head -1 | sed 's/learner matmuls: //')"
# The update's tasks and the products' threads, as the learner logged them.
tasks="$(grep -o 'learner: [0-9]* update task(s), [0-9]* GEMM thread(s) each' "$TMP/run/learner.log" | head -1 | grep -o '[0-9][0-9]*' | tr '\n' ' ')"
# The learner's threads as deploy/train.sh chooses them when not given: the cores the actors leave.
[ "$THREADS" -gt 0 ] || THREADS=$(( $(nproc) - ACTORS )); [ "$THREADS" -ge 1 ] || THREADS=1
python3 - "$TMP/run/progress.csv" "$matmuls" "$ACTORS" "$THREADS" "$tasks" <<'PY'
import csv, json, re, sys
rows = list(csv.DictReader(open(sys.argv[1])))
if len(rows) < 3:
    sys.exit("train_speed.sh: fewer than 3 iterations; give more --steps")
first, last = rows[0], rows[-1]
span = float(last["elapsed_s"]) - float(first["elapsed_s"])
steps = int(last["env_steps"]) - int(first["env_steps"])
rest = rows[1:]
update = sum(float(r["update_s"]) for r in rest) / len(rest)
idle = sum(float(r["learner_idle_s"]) for r in rest)
busy = float(last["actor_busy_fraction"])
matmuls = sys.argv[2]
m = re.match(r"(\S+) (\S+)(?: \(isa (\S+), kernel ([^)]+)\))?", matmuls)
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown")
print(json.dumps({
    "cpu": cpu,
    "scene": "intersection", "agents": 30, "actors": int(sys.argv[3]),
    "learner_threads": int(sys.argv[4]),
    "update_threads": int(sys.argv[5].split()[0]) if sys.argv[5].split() else 1,
    "gemm_threads": int(sys.argv[5].split()[1]) if len(sys.argv[5].split()) > 1 else int(sys.argv[4]),
    "matmul": m.group(1) if m else matmuls, "precision": m.group(2) if m else "",
    "isa": (m.group(3) or "") if m else "", "kernel": (m.group(4) or "") if m else "",
    "iterations": len(rows), "env_steps": int(last["env_steps"]),
    "env_steps_per_s": round(steps / span, 1),
    "agent_steps_per_iteration": round((int(last["agent_steps"]) - int(first["agent_steps"])) / len(rest), 1),
    "update_s_mean": round(update, 3),
    "sample_s_mean": round(busy * span * int(sys.argv[3]) / len(rest), 3),
    "learner_idle_fraction": round(idle / span, 3),
    "actor_busy_fraction": round(busy, 3),
}))
PY
