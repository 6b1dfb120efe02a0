#!/usr/bin/env bash
# What a finished run leaves for git, so that a campaign spread over sessions and machines loses
# nothing but the runs in flight: DEST/RUN_NAME/ gets the run's progress.csv, its policy export
# (policy.bin, about 0.4 MB; the 7 MB checkpoint.bin stays in the run directory for resuming),
# its test evaluations under the three protocols (protocols.csv: final, last3, authors; made
# here while the snapshots exist), its evaluation with 0/25/50/75 % rule-based vehicles
# (evaluation.csv), the machine it ran on and how long collecting took (hardware.txt), and how
# lives ended per scene (ends_by_source.csv, about 0.1 MB; runs trained before it have none).
# Collecting again replaces them.
# Usage: deploy/campaign/collect_run.sh RUN_DIR DEST [--episodes N]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
source "$ROOT/deploy/csv.sh"
case "${1:-}" in -h|--help) sed -n '2,10p' "$0"; exit 0 ;; esac
RUN="${1:?usage: collect_run.sh RUN_DIR DEST [--episodes N]}" DEST="${2:?usage: collect_run.sh RUN_DIR DEST}"
shift 2
EPISODES=20
while [ $# -gt 0 ]; do
  case "$1" in
    --episodes) EPISODES="${2:?--episodes needs a number}"; shift 2 ;;
    *) echo "collect_run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
for f in progress.csv checkpoint.bin; do
  [ -f "$RUN/$f" ] || { echo "collect_run.sh: $RUN/$f is missing: not a finished run" >&2; exit 2; }
done
name="$(basename "$RUN")" out="$DEST/$(basename "$RUN")"
# The label: the name without its scene and seed ("copo", "copo_authors_code").
label="${name%_s[0-9]*}"
for scene in $("$BUILD/learner/copo_export" --list-scenes); do label="${label#${scene}_}"; done
started="$(date +%s)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$BUILD/learner/copo_export" --run-dir "$RUN" > /dev/null
export OMP_NUM_THREADS=1
"$BUILD/learner/copo_eval" --run-dir "$RUN" --episodes "$EPISODES" --label "$label" \
  --protocol-csv "$tmp/protocols.csv" > "$tmp/protocols.log"
"$BUILD/learner/copo_eval" --checkpoint "$RUN/policy.bin" --episodes "$EPISODES" \
  --idm-fractions 0,0.25,0.5,0.75 --csv "$tmp/evaluation.csv" > /dev/null
{
  echo "cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1)"
  echo "cores: $(nproc --all) (the run: OMP_NUM_THREADS=${OMP_NUM_THREADS:-unset})"
  echo "build: $(grep -m1 '^CMAKE_BUILD_TYPE' "$BUILD/CMakeCache.txt" 2>/dev/null | cut -d= -f2) native=$(grep -m1 '^COPO_NATIVE' "$BUILD/CMakeCache.txt" 2>/dev/null | cut -d= -f2)"
  # The commit the binaries were built from: a frozen build records it (campaign_lanes.sh);
  # otherwise the tree's, marked when it has uncommitted changes.
  if [ -f "$BUILD/build_commit" ]; then
    echo "commit: $(cat "$BUILD/build_commit")"
  else
    echo "commit: $(git -C "$ROOT" rev-parse --short HEAD 2> /dev/null || echo unknown)$(git -C "$ROOT" diff --quiet HEAD 2> /dev/null || echo '-dirty')"
  fi
  # The learner's matmul backend and precision as the run resolved it (its train.log).
  echo "precision: $(grep -ho 'learner matmuls: .*' "$RUN/train.log" 2> /dev/null | tail -1 | sed 's/^learner matmuls: //' || true)"
  echo "env_steps: $(csv_last "$RUN/progress.csv" env_steps)"
  echo "env_steps_per_s_last_segment: $(csv_last "$RUN/progress.csv" env_steps_per_s)"
  echo "collected: $(date -u +%FT%TZ)"
  echo "collect_seconds: $(($(date +%s) - started))"  # the evaluations (campaign_estimate.py)
} > "$tmp/hardware.txt"
# Staged beside DEST/RUN and renamed into place: a lane stopped while collecting leaves either
# the old collection or the new one, never a part (campaign.sh counts a run with protocols.csv
# as collected).
mkdir -p "$DEST"
stage="$out.staged.$$"
rm -rf "$stage" && mkdir "$stage"
cp "$RUN/progress.csv" "$RUN/policy.bin" "$tmp/protocols.csv" "$tmp/evaluation.csv" "$tmp/hardware.txt" "$stage/"
[ -f "$RUN/ends_by_source.csv" ] && cp "$RUN/ends_by_source.csv" "$stage/"
if [ -d "$out" ]; then
  mv "$out" "$out.old.$$" && mv "$stage" "$out" && rm -rf "$out.old.$$"
else
  mv "$stage" "$out"
fi
echo "collected $RUN -> $out" >&2
