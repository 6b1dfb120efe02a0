#!/usr/bin/env bash
# Brings the evaluation.csv of collected runs up to the columns the current copo_eval writes
# (e.g. the driving-style columns: speed, lives, agents), from each run's committed policy.bin,
# with the evaluation collect_run.sh made (same episodes and seeds). The evaluation is
# deterministic, so every column the old file has must come out the same: a run whose figures
# differ is left untouched and reported, and the script fails. Main keeps one export per scene x
# algorithm: under docs/results the others are restored first (deploy/campaign/fetch_exports.sh); a run
# still without one is reported and skipped.
# Usage: deploy/campaign/campaign_reevaluate.sh [DIR (default docs/results/campaign)] [--episodes N]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
DIR="$ROOT/docs/results/campaign" EPISODES=20
while [ $# -gt 0 ]; do
  case "$1" in
    --episodes) EPISODES="${2:?--episodes needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    -*) echo "campaign_reevaluate.sh: unknown argument '$1'" >&2; exit 2 ;;
    *) DIR="$1"; shift ;;
  esac
done
[ -d "$DIR" ] || { echo "campaign_reevaluate.sh: no directory $DIR" >&2; exit 2; }
DIR="$(cd "$DIR" && pwd)"
case "$DIR" in
  "$ROOT"/docs/results|"$ROOT"/docs/results/*)
    bash "$ROOT/deploy/campaign/fetch_exports.sh" --quiet "$DIR" \
      || echo "campaign_reevaluate.sh: deploy/campaign/fetch_exports.sh could not restore every export" >&2 ;;
esac
[ -x "$BUILD/learner/copo_eval" ] || { echo "campaign_reevaluate.sh: $BUILD/learner/copo_eval missing (deploy/build.sh)" >&2; exit 2; }
export OMP_NUM_THREADS=1
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
updated=0 current=0 differ=0 absent=0
for run in "$DIR"/*_s[0-9]*; do
  [ -f "$run/evaluation.csv" ] || continue
  if [ ! -f "$run/policy.bin" ]; then
    echo "campaign_reevaluate.sh: $run: no policy.bin (deploy/campaign/fetch_exports.sh restores those of docs/results/EXPORTS.sha256); skipped" >&2
    absent=$((absent + 1))
    continue
  fi
  rm -f "$tmp/evaluation.csv"
  "$BUILD/learner/copo_eval" --checkpoint "$run/policy.bin" --episodes "$EPISODES" \
    --idm-fractions 0,0.25,0.5,0.75 --csv "$tmp/evaluation.csv" > /dev/null
  if [ "$(head -1 "$tmp/evaluation.csv")" = "$(head -1 "$run/evaluation.csv")" ]; then
    current=$((current + 1))
    continue
  fi
  # The old columns, by name, must agree exactly (the checkpoint column names the source, which
  # may have been the run directory; it is kept from the old file).
  if ! python3 - "$run/evaluation.csv" "$tmp/evaluation.csv" <<'EOF'
import csv, sys
old = list(csv.DictReader(open(sys.argv[1])))
new = list(csv.DictReader(open(sys.argv[2])))
if len(old) != len(new):
    sys.exit(f"{len(old)} rows before, {len(new)} now")
for o, n in zip(old, new):
    for k, v in o.items():
        if k != "checkpoint" and n.get(k) != v:
            sys.exit(f"idm_fraction {o['idm_fraction']}: {k} was {v}, now {n.get(k)}")
    n["checkpoint"] = o.get("checkpoint", n["checkpoint"])
with open(sys.argv[2], "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(new[0].keys()), lineterminator="\n")
    w.writeheader()
    w.writerows(new)
EOF
  then
    echo "campaign_reevaluate.sh: $run: the evaluation differs from the committed one; left as it was" >&2
    differ=$((differ + 1))
    continue
  fi
  cp "$tmp/evaluation.csv" "$run/evaluation.csv.staged" && mv "$run/evaluation.csv.staged" "$run/evaluation.csv"
  updated=$((updated + 1))
done
echo "campaign_reevaluate.sh: $updated updated, $current already current, $differ differ, $absent without an export" >&2
[ "$differ" -eq 0 ]
