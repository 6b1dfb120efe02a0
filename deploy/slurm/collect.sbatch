#!/usr/bin/env bash
# After the array (submit.sh makes it depend on it): a summary of which runs of the grid are
# finished, in OUT/slurm/summary.txt, and, when the runs were collected, the campaign's tables.
#SBATCH --job-name=copo-collect
#SBATCH --cpus-per-task=1
set -uo pipefail
ROOT="${COPO_ROOT:?COPO_ROOT}"
summary="${OUT:?OUT}/slurm/summary.txt"
: > "$summary"
finished=0 total=0
while read -r scene algo seed; do
  [ -n "${seed:-}" ] || continue
  total=$((total + 1))
  run="${scene}_${algo}_s${seed}"
  if [ -f "$OUT/$run/done" ]; then state=finished finished=$((finished + 1)); else state=unfinished; fi
  steps="$(tail -1 "$OUT/$run/progress.csv" 2> /dev/null | cut -d, -f2)"
  echo "$run $state ${steps:-0}" >> "$summary"
done < "${GRID:?GRID}"
echo "$finished of $total finished" >> "$summary"
if [ -n "${COLLECT:-}" ] && ls "$COLLECT"/*/protocols.csv > /dev/null 2>&1; then
  python3 "$ROOT/deploy/campaign/campaign_table.py" "$COLLECT" > "$COLLECT/tables.md"
fi
cat "$summary"
