#!/usr/bin/env bash
# The CoPO authors' released policies (decisionforce/CoPO copo_code/copo/best_checkpoints/*.npz)
# as policy exports of ours, and their evaluation in our scenes as MetaDrive's evaluation of them
# runs (../shared/reference/metadrive/README.md): MetaDrive's ego-state conventions, delay_done
# 25, 20 episodes, a CoPO policy at its fixed LCF (the authors' lookup table's "Best" entry).
# Usage: tests/fidelity/authors_policies.sh NPZ_DIR OUT_DIR [EPISODES] [POLICY ...]
#   POLICY: copo_inter ippo_round ccppo_tollgate ... (default: the six of the Intersection and
#   the Roundabout). Writes OUT_DIR/NAME.bin and appends to OUT_DIR/authors_policies_in_our_scenes.csv.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COPO_BUILD_DIR:-$ROOT/build}"
NPZ="${1:?usage: authors_policies.sh NPZ_DIR OUT_DIR [EPISODES] [POLICY ...]}"
OUT="${2:?usage: authors_policies.sh NPZ_DIR OUT_DIR [EPISODES] [POLICY ...]}"
EPISODES="${3:-20}"
shift $(($# < 3 ? $# : 3))
POLICIES=("$@")
[ ${#POLICIES[@]} -gt 0 ] || POLICIES=(copo_inter ippo_inter ccppo_inter copo_round ippo_round ccppo_round)
mkdir -p "$OUT"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# The LCF of each CoPO policy (u = degrees / 90): the authors' get_policy_function.py lookup
# table's "Best" entries; MetaDrive's evaluation holds it fixed.
lcf() {
  case "$1" in
    copo_inter) echo 0.36824979071031544 ;;
    copo_round) echo 0.2914212175433245 ;;
    copo_tollgate) echo 0.5575323092877565 ;;
    copo_bottle) echo 0.20677767223433444 ;;
    copo_parking) echo 0.21065708838011088 ;;
    *) echo 0 ;;
  esac
}
for name in "${POLICIES[@]}"; do
  algo="${name%%_*}" suffix="${name#*_}"
  case "$suffix" in
    inter) scene=intersection ;; round) scene=roundabout ;; tollgate) scene=tollgate ;;
    bottle) scene=bottleneck ;; parking) scene=parking_lot ;;
    *) echo "authors_policies.sh: unknown policy '$name'" >&2; exit 2 ;;
  esac
  ours="$algo"
  [ "$algo" = ippo ] && ours=ipo
  python3 "$ROOT/deploy/campaign/import_authors_policy.py" "$NPZ/$name.npz" "$tmp/$name.txt" > /dev/null
  cat > "$tmp/$name.pbtxt" <<CFG
preset: "authors-code"
scene { name: "$scene" metadrive_ego_obs: true delay_done: 25 }
algorithm: "$ours"
CFG
  "$BUILD/learner/copo_export" --import-weights "$tmp/$name.txt" --config "$tmp/$name.pbtxt" \
    --lcf-mean "$(lcf "$name")" --lcf-std 1e-6 --out "$OUT/$name.bin" > /dev/null
  OMP_NUM_THREADS=1 "$BUILD/learner/copo_eval" --policy "$OUT/$name.bin" --episodes "$EPISODES" \
    --label "authors_$algo" --csv "$OUT/authors_policies_in_our_scenes.csv" > /dev/null
  echo "authors_policies.sh: $name evaluated in $scene" >&2
done
