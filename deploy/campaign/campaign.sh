#!/usr/bin/env bash
# The campaign of issue 17 as one ordered list of 1 M-step runs, most needed first. Start one
# lane per free core, on one machine or several sharing the run directory: the lanes walk the
# same list, and deploy/campaign/sweep.sh locks each run, so each is trained once. Resumable: a stopped
# lane continues its run from the last checkpoint, and a run collected into the campaign
# directory (on any machine) is never trained again.
# Usage: deploy/campaign/campaign.sh [--out runs/campaign] [--collect docs/results/campaign] [--status]
#          [--until WHEN]
#   --status   list every run of the plan and its state (collected, finished, being trained,
#              env steps so far, not started); trains nothing
#   --list     print the plan's runs, "scene algo seed" a line (deploy/slurm/submit.sh --plan)
#   --until    start (or resume) no run that is not expected to end, collected, by WHEN (what
#              date -d reads: "05:30", "2026-12-18 05:30 UTC", "+150 min"), so that a session's
#              end, whose machine takes the run directory with it, cuts no run off; the
#              expectation is deploy/campaign/campaign_estimate.py's (the collected runs' median); a lane
#              passes by the runs that do not fit and ends when none does
# Set COPO_BUILD_DIR to train with a frozen build while the tree is being rebuilt, and run the
# lane at a low priority beside other work: nice -n 19 deploy/campaign/campaign.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
source "$ROOT/deploy/csv.sh"
OUT="$ROOT/runs/campaign" COLLECT="$ROOT/docs/results/campaign" STATUS=0 UNTIL=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="${2:?--out needs a directory}"; shift 2 ;;
    --collect) COLLECT="${2:?--collect needs a directory}"; shift 2 ;;
    --status) STATUS=1; shift ;;
    --list) STATUS=2; shift ;;
    --until)
      UNTIL="$(date -d "${2:?--until needs a time}" +%s 2> /dev/null)" \
        || { echo "campaign.sh: --until '$2' is not a time date -d reads" >&2; exit 2; }
      shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "campaign.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"  # one core per lane
STEPS=1000000 SNAPSHOT=16000  # the authors' checkpoint interval: 10 iterations of 1600 env steps

# scene, algorithms (deploy/configs/SCENE_ALGO.pbtxt), seeds; in the order of the issue's
# targets. Seed by seed, the algorithms of a line side by side, so that a campaign stopped early
# still has pairs to compare. The authors-code preset (their code's 40 m neighbourhood, KL 0.2,
# delay_done 25) comes early: the published figures were trained with it, and its IPO is the
# control for its CoPO (KL 0.2 and delay_done 25 are IPO's too). copo_radius40 is the paper
# preset with the 40 m radius only: which of the three differences moves CoPO (next, as the
# control left IPO where the paper preset has it while CoPO gained 0.08). The Roundabout's
# copo_radius40 comes last: its authors-code CoPO drove slower than the paper one without
# crashing less, and this tells the radius from the preset's other two differences there.
# The last two lines take the claim on the two proven scenes to 8 seeds against 8: the 40 m
# CoPO's seeds 4-7, seed by seed on both scenes, then the Roundabout's authors-code IPO control.
# A line's scenes may be a comma list too (seed by seed, its scenes side by side).
# The network3 line re-runs IPO and CoPO on the three scenes whose road networks changed to
# MetaDrive's (road_network_version 3; the Tollgate with MetaDrive's rules as well), 2 seeds each,
# from a build of that version (campaign_lanes.sh start --refreeze). Its first two runs, on
# version 2 (the Bottleneck's yellow line not ending an agent, the westward exits 10 m long), are
# kept as docs/results/campaign/bottleneck_*_network2_s0.
PLAN="
intersection copo,ipo 5 6 7
intersection copo_authors_code 0 1 2 3
intersection ipo_authors_code 0 1 2 3
intersection copo_radius40 0 1 2 3
roundabout copo,ipo 7 6 5 4 0 1 2 3
roundabout copo_authors_code 0 1 2 3
tollgate copo,ipo 0 1 2 3
bottleneck copo,ipo 0 1 2 3
parking_lot copo,ipo 0 1 2 3
intersection cl,mfpo 0 1 2 3
roundabout cl,mfpo 0 1 2 3
intersection ccppo 0 1
tollgate copo_metadrive_rules,ipo_metadrive_rules 0 1
roundabout copo_radius40 0 1 2 3
intersection copo,ipo 0 1 2 3 4
intersection,roundabout copo_radius40 4 5 6 7
roundabout ipo_authors_code 0 1 2 3
bottleneck,tollgate,roundabout copo_network3,ipo_network3 0 1
"

# The runs in plan order, one "scene algo seed" per line.
runs() {
  echo "$PLAN" | while read -r scenes algos seeds; do
    [ -n "$scenes" ] || continue
    for seed in $seeds; do
      for scene in ${scenes//,/ }; do
        for algo in ${algos//,/ }; do echo "$scene $algo $seed"; done
      done
    done
  done
}
for cfg in $(runs | awk '{ print $1 "_" $2 }' | sort -u); do
  [ -f "$ROOT/deploy/configs/$cfg.pbtxt" ] || { echo "campaign.sh: no config deploy/configs/$cfg.pbtxt" >&2; exit 2; }
done

if [ "$STATUS" -eq 2 ]; then
  runs  # the plan's runs, "scene algo seed" a line (deploy/slurm/submit.sh --plan)
  exit 0
fi
if [ "$STATUS" -eq 1 ]; then
  total=0 collected=0
  while read -r scene algo seed; do
    name="${scene}_${algo}_s${seed}" dir="$OUT/${scene}_${algo}_s${seed}" total=$((total + 1))
    if [ -f "$COLLECT/$name/protocols.csv" ]; then
      state="collected" collected=$((collected + 1))
    elif [ -f "$dir/done" ]; then
      state="finished, not collected"
    elif [ -f "$OUT/.locks/$name" ] && ! flock -n "$OUT/.locks/$name" true; then
      state="being trained: $(csv_last "$dir/progress.csv" env_steps 2>/dev/null || echo 0) env steps"
    elif [ -f "$dir/progress.csv" ]; then
      state="stopped at $(csv_last "$dir/progress.csv" env_steps) env steps"
    else
      state="not started"
    fi
    printf '%-40s %s\n' "$name" "$state"
  done < <(runs)
  echo "$collected of $total runs collected in $COLLECT"
  exit 0
fi

# Whether the run is expected to end before --until (yes without --until or an estimate).
fits() {
  local name="$1" dir="$2" done=0 est basis
  [ -n "$UNTIL" ] || return 0
  [ -f "$COLLECT/$name/protocols.csv" ] || [ -f "$dir/done" ] && return 0  # sweep.sh passes it by
  [ -f "$dir/progress.csv" ] && done="$(csv_last "$dir/progress.csv" env_steps 2> /dev/null || echo 0)"
  read -r est basis < <(python3 "$ROOT/deploy/campaign/campaign_estimate.py" --collect "$COLLECT" \
    --done "${done:-0}" --steps "$STEPS" "$name")
  [[ "$est" =~ ^[0-9]+$ ]] || return 0  # "unknown": nothing collected to go by
  if [ $(($(date +%s) + est)) -gt "$UNTIL" ]; then
    echo "campaign: $name would take about $((est / 60)) min ($basis) and end after $(date -d "@$UNTIL" +%H:%M): left for later" >&2
    return 1
  fi
}

while read -r scene algo seed; do
  name="${scene}_${algo}_s${seed}"
  fits "$name" "$OUT/$name" || continue
  # A run that another lane holds is passed by (sweep.sh); this lane takes the next.
  bash "$ROOT/deploy/campaign/sweep.sh" --scenes "$scene" --algos "$algo" --seeds "$seed" --steps "$STEPS" \
    --snapshot-every "$SNAPSHOT" --out "$OUT" --collect "$COLLECT" < /dev/null || exit $?
done < <(runs)
if [ -n "$UNTIL" ]; then
  echo "campaign: every run of the plan is finished, held by another lane or would end after $(date -d "@$UNTIL" +%H:%M)" >&2
else
  echo "campaign: every run of the plan is finished or held by another lane" >&2
fi
