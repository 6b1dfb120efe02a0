#!/usr/bin/env bash
# The campaign's figures (issue 17) from the runs committed in docs/results/campaign:
#   fig2_SCENE.png  Figure 2 of the paper: training success over env steps, the mean and std
#                   band over seeds, every algorithm of the scene in one panel;
#   lcf_SCENE.png   the LCF mean over env steps (CoPO seeds, mean and std band over seeds); the
#                   Intersection's beside the authors' released CoPO run (success and LCF of
#                   its progress.csv in decisionforce/CoPO, copo_code/copo/eval/
#                   demo_raw_checkpoints: docs/results/campaign/authors_intersection_progress.csv).
# A run directory is SCENE_ALGO_sSEED with a progress.csv (deploy/campaign/collect_run.sh writes it).
# Usage: deploy/campaign/campaign_figures.sh [CAMPAIGN_DIR] [OUT_DIR]   (both default docs/results/campaign)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
case "${1:-}" in -h|--help) sed -n '2,10p' "$0"; exit 0 ;; esac
DIR="${1:-$ROOT/docs/results/campaign}"
OUT="${2:-$DIR}"
[ -d "$DIR" ] || { echo "campaign_figures.sh: no directory $DIR" >&2; exit 2; }
for t in copo_plot copo_export; do
  [ -x "$BUILD/learner/$t" ] || { echo "campaign_figures.sh: $BUILD/learner/$t missing (deploy/build.sh)" >&2; exit 2; }
done
AUTHORS="$ROOT/docs/results/campaign/authors_intersection_progress.csv"
mkdir -p "$OUT"
made=0
for scene in $("$BUILD/learner/copo_export" --list-scenes); do
  declare -A runs=()
  for d in "$DIR/${scene}"_*_s*; do
    [ -f "$d/progress.csv" ] || continue
    name="$(basename "$d")"
    algo="${name#"${scene}"_}"
    algo="${algo%_s*}"
    runs[$algo]="${runs[$algo]:+${runs[$algo]},}$d"
  done
  if [ ${#runs[@]} -eq 0 ]; then unset runs; continue; fi
  curves=()
  for algo in $(printf '%s\n' "${!runs[@]}" | sort); do curves+=("$algo=${runs[$algo]}"); done
  [ "$scene" = intersection ] && [ -f "$AUTHORS" ] && curves+=("authors' released CoPO run=$AUTHORS")
  "$BUILD/learner/copo_plot" --out "$OUT/fig2_${scene}.png" --column success_rate --smooth 10 \
    --title "$scene: training success, mean and std over seeds" --ylabel "success rate" "${curves[@]}"
  made=$((made + 1))
  if [ -n "${runs[copo]:-}" ]; then
    lcf=("copo=${runs[copo]}")
    [ "$scene" = intersection ] && [ -f "$AUTHORS" ] && lcf+=("authors' released run=$AUTHORS")
    "$BUILD/learner/copo_plot" --out "$OUT/lcf_${scene}.png" --column lcf_mean_deg --smooth 10 \
      --title "$scene: LCF mean, mean and std over seeds" --ylabel "LCF mean (deg)" "${lcf[@]}"
  fi
  unset runs
done
[ "$made" -gt 0 ] || { echo "campaign_figures.sh: no run directories with a progress.csv in $DIR" >&2; exit 1; }
echo "campaign_figures.sh: $made scene(s) drawn into $OUT" >&2
