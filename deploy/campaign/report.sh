#!/usr/bin/env bash
# One report over a set of runs named SCENE_ALGO_sSEED (deploy/campaign/sweep.sh makes them): learning
# curves per scene (mean and std over seeds; curriculum phases for CL), the LCF of CoPO over
# training, the evaluation of every final checkpoint (20 episodes, the paper's protocol), the
# generalisation table with 0 / 25 / 50 / 75 % rule-based vehicles, trajectory figures of the
# trained populations, and, for runs with snapshots (deploy/campaign/sweep.sh --snapshot-every), the test
# success of every snapshot over training and the test success under three protocols side by side
# (final checkpoint; mean of the last three; the authors' best of the top-5 snapshots by training
# reward plus the final, which the published figures used: copo_eval --run-dir). Writes PNG, CSV
# and OUT/README.md, which gathers them.
# A run directory's final file is its checkpoint.bin or its export policy.bin (copo_export), its
# snapshots snapshots/checkpoint_N.bin or policy_N.bin: results in git keep the exports (those
# main does not keep are on the branch `results`: deploy/campaign/fetch_exports.sh, run first here when
# --runs is under docs/results).
# Usage: deploy/campaign/report.sh [--runs DIR] [--out DIR] [--episodes N] [--fractions 0,0.25,0.5,0.75]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
RUNS="$ROOT/runs/sweep" OUT="$ROOT/docs/results" EPISODES=20 FRACTIONS="0,0.25,0.5,0.75"
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) RUNS="${2:?--runs needs a directory}"; shift 2 ;;
    --out) OUT="${2:?--out needs a directory}"; shift 2 ;;
    --episodes) EPISODES="${2:?--episodes needs a number}"; shift 2 ;;
    --fractions) FRACTIONS="${2:?--fractions needs a list}"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "report.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -d "$RUNS" ] || { echo "report.sh: no run directory $RUNS" >&2; exit 2; }
# The committed runs (--runs docs/results/runs) keep their exports on the branch `results`:
# without them the report would leave those runs out.
case "$(cd "$RUNS" && pwd)" in
  "$ROOT"/docs/results|"$ROOT"/docs/results/*)
    bash "$ROOT/deploy/campaign/fetch_exports.sh" --quiet "$(cd "$RUNS" && pwd)" \
      || { echo "report.sh: the exports of $RUNS are not all there (deploy/campaign/fetch_exports.sh)" >&2; exit 2; } ;;
esac
for t in copo_eval copo_plot copo_export; do
  [ -x "$BUILD/learner/$t" ] || bash "$ROOT/deploy/build.sh"
done
mkdir -p "$OUT"
# The registered scenes, in their order (scene plug-ins register themselves).
SCENES="$("$BUILD/learner/copo_export" --list-scenes | tr '\n' ' ')"
declare -A GROUP  # "scene algo" -> comma-separated run directories
for d in "$RUNS"/*_s[0-9]*; do
  [ -f "$d/progress.csv" ] && [ "$(wc -l < "$d/progress.csv")" -gt 1 ] || continue
  name="$(basename "$d")"
  seedless="${name%_s[0-9]*}"
  for scene in $SCENES; do
    case "$seedless" in "${scene}_"*) GROUP["$scene ${seedless#${scene}_}"]+="${GROUP["$scene ${seedless#${scene}_}"]:+,}$d" ;; esac
  done
done
[ ${#GROUP[@]} -gt 0 ] || { echo "report.sh: no runs named SCENE_ALGO_sSEED with progress in $RUNS" >&2; exit 2; }
# "copo_authors_code" -> "CoPO authors-code": the algorithm's name, then the config's variant.
label() {
  local base="${1%%_*}" variant=""
  [ "$1" = "$base" ] || variant=" $(tr _ - <<< "${1#*_}")"
  case "$base" in copo) base=CoPO ;; ipo) base=IPO ;; mfpo) base=MFPO ;; cl) base=CL ;; ccppo) base=CCPPO ;; esac
  echo "$base$variant"
}
EVAL="$OUT/evaluation.csv"
# An evaluation kept from a copo_eval of other columns is made again (one header per table).
EVAL_HEADER="$("$BUILD/learner/copo_eval" --csv-header)"
rm -f "$EVAL"
# Evaluations are kept from an earlier report: NAME.csv is reused when NAME.key holds the same
# key (what was evaluated, with the checkpoints' cksums; copo_eval is seeded, so a rerun would
# give the same rows). Re-evaluating every run and snapshot each time took most of the report.
kept() {  # kept NAME KEY
  [ -f "$1.csv" ] && [ -f "$1.key" ] && [ "$(cat "$1.key")" = "$2" ] \
    && { [ "$(basename "$(dirname "$1")")" != evaluations ] || [ "$(head -n 1 "$1.csv")" = "$EVAL_HEADER" ]; }
}
# A run's final file: its checkpoint, or else its policy export (what results in git keep).
final_file() {
  if [ -f "$1/checkpoint.bin" ]; then echo "$1/checkpoint.bin"; else echo "$1/policy.bin"; fi
}
# A run's snapshots, one file per env-step count: the checkpoint where both forms are kept.
snapshot_files() {
  local f steps
  for f in "$1"/snapshots/checkpoint_*.bin "$1"/snapshots/policy_*.bin; do
    [ -f "$f" ] || continue
    steps="${f##*_}"
    case "$f" in */policy_*) [ -f "$1/snapshots/checkpoint_$steps" ] && continue ;; esac
    echo "${steps%.bin} $f"
  done | sort -n | cut -d' ' -f2-
}
# What a policy file's evaluation depends on: the cksum of its export (a checkpoint is exported
# to a temporary file first; exports are deterministic), so that a result keeps its cached
# evaluation when its checkpoint is replaced by the export.
policy_id() {
  local f="$1" tmp id
  case "$(basename "$f")" in
    policy*.bin) cksum < "$f" ;;
    *) tmp="$(mktemp -d)"
       "$BUILD/learner/copo_export" --checkpoint "$f" --out "$tmp/$(basename "$f")" > /dev/null
       id="$(cksum < "$tmp/$(basename "$f")")"; rm -rf "$tmp"; echo "$id" ;;
  esac
}
# The env steps and policy_id of every snapshot of run $1.
snapshots_key() {
  local f name
  for f in $(snapshot_files "$1"); do
    name="$(basename "$f")"; name="${name#*_}"
    printf '%s:%s ' "${name%.bin}" "$(policy_id "$f")"
  done
}
# Test success of each snapshot of run $1 (no rule-based vehicles), as OUT/test_curves/RUN.csv
# with the columns copo_plot reads (env_steps first).
test_curve() {
  local d="$1" tmp name key
  [ -n "$(snapshot_files "$d")" ] || return 0
  mkdir -p "$OUT/test_curves"
  name="$OUT/test_curves/$(basename "$d")"
  key="episodes $EPISODES $(snapshots_key "$d")"
  if kept "$name" "$key"; then
    echo "report: $(basename "$d"): test curve of an earlier report kept (same snapshots)" >&2
    return 0
  fi
  tmp="$(mktemp -d)/evaluation.csv"  # a new file: copo_eval writes the header only then
  for snap in $(snapshot_files "$d"); do
    "$BUILD/learner/copo_eval" --checkpoint "$snap" --episodes "$EPISODES" --idm-fractions 0 --csv "$tmp" > /dev/null
  done
  awk -F, 'NR == 1 { print "env_steps,success_rate,success_std,failures_per_episode"; next }
    { print $4 "," $6 "," $7 "," $12 }' "$tmp" | { read -r h; echo "$h"; sort -t, -k1,1n; } > "$name.csv"
  echo "$key" > "$name.key"
  rm -rf "$(dirname "$tmp")"
}
# Evaluation of run $1's final checkpoint (label $2; trajectory figure $3 unless empty), appended
# to $EVAL; kept in OUT/evaluations/.
final_evaluation() {
  local d="$1" label="$2" picture="$3" name key tmp extra=()
  mkdir -p "$OUT/evaluations"
  name="$OUT/evaluations/$(basename "$d")"
  key="episodes $EPISODES fractions $FRACTIONS label $label picture ${picture:+$(basename "$picture")} policy $(policy_id "$(final_file "$d")")"
  if kept "$name" "$key" && { [ -z "$picture" ] || [ -s "$picture" ]; }; then
    echo "report: $(basename "$d"): evaluation of an earlier report kept (same checkpoint)" >&2
  else
    [ -n "$picture" ] && extra=(--trajectory "$picture" --at 300 --width 1200)
    tmp="$(mktemp -d)/evaluation.csv"  # a new file: copo_eval writes the header only then
    "$BUILD/learner/copo_eval" --checkpoint "$(final_file "$d")" --episodes "$EPISODES" \
      --idm-fractions "$FRACTIONS" --label "$label" --csv "$tmp" "${extra[@]}"
    mv "$tmp" "$name.csv" && rmdir "$(dirname "$tmp")"
    echo "$key" > "$name.key"
  fi
  # The checkpoint column names where it is now (a kept row may come from another run directory).
  [ -f "$EVAL" ] || head -n 1 "$name.csv" > "$EVAL"
  awk -F, -v OFS=, -v path="$(final_file "$d")" 'NR > 1 { $NF = path; print }' "$name.csv" >> "$EVAL"
}
# The three test protocols of run $1 (label $2), for runs with snapshots, appended to $PROTO; kept
# in OUT/protocols/ like the evaluations.
PROTO="$OUT/protocols.csv"
rm -f "$PROTO"
protocol_evaluation() {
  local d="$1" label="$2" name key tmp
  [ -n "$(snapshot_files "$d")" ] || return 0
  mkdir -p "$OUT/protocols"
  name="$OUT/protocols/$(basename "$d")"
  key="episodes $EPISODES label $label final $(policy_id "$(final_file "$d")") progress $(cksum < "$d/progress.csv") $(snapshots_key "$d")"
  if kept "$name" "$key"; then
    echo "report: $(basename "$d"): test protocols of an earlier report kept" >&2
  else
    tmp="$(mktemp -d)/protocols.csv"
    # A run whose checkpoints disagree (e.g. another run's checkpoint copied in) is named and
    # left out of the protocol table; the rest of the report goes on.
    if ! "$BUILD/learner/copo_eval" --run-dir "$d" --episodes "$EPISODES" --label "$label" --protocol-csv "$tmp" > /dev/null; then
      echo "report: $(basename "$d"): test protocols failed (the error above); left out" >&2
      rm -rf "$(dirname "$tmp")" "$name.csv" "$name.key"
      return 0
    fi
    mv "$tmp" "$name.csv" && rmdir "$(dirname "$tmp")"
    echo "$key" > "$name.key"
  fi
  [ -f "$PROTO" ] || head -n 1 "$name.csv" > "$PROTO"
  awk -F, -v OFS=, -v path="$d" 'NR > 1 { $1 = path; print }' "$name.csv" >> "$PROTO"
}
scenes=$(printf '%s\n' "${!GROUP[@]}" | cut -d' ' -f1 | sort -u)
for scene in $scenes; do
  curves=() lcf_curves=() test_curves=()
  for key in $(printf '%s\n' "${!GROUP[@]}" | grep "^$scene " | cut -d' ' -f2 | sort); do
    curves+=("$(label "$key")=${GROUP["$scene $key"]}")
    first="${GROUP["$scene $key"]%%,*}"
    case "$key" in copo|copo_*) [ "$key" = copo_fixed_lcf ] || lcf_curves+=("$(label "$key")=$first") ;; esac
    IFS=, read -ra dirs <<< "${GROUP["$scene $key"]}"
    tested=()
    for d in "${dirs[@]}"; do
      test_curve "$d"
      [ -f "$OUT/test_curves/$(basename "$d").csv" ] && tested+=("$OUT/test_curves/$(basename "$d").csv")
    done
    [ ${#tested[@]} -gt 0 ] && test_curves+=("$(label "$key")=$(IFS=,; echo "${tested[*]}")")
    for d in "${dirs[@]}"; do
      [ -f "$d/checkpoint.bin" ] || [ -f "$d/policy.bin" ] || continue
      picture=""
      [ "$d" = "$first" ] && picture="$OUT/${scene}_${key}_trajectory.png"
      final_evaluation "$d" "$(label "$key")" "$picture"
      protocol_evaluation "$d" "$(label "$key")"
    done
  done
  if [ ${#lcf_curves[@]} -gt 0 ]; then
    "$BUILD/learner/copo_plot" --out "$OUT/${scene}_lcf.png" --column lcf_mean_deg --band-column lcf_std_deg \
      --title "$scene: LCF mean and std (degrees)" --ylabel "LCF (deg)" "${lcf_curves[@]}"
  fi
  "$BUILD/learner/copo_plot" --out "$OUT/${scene}_success.png" --title "$scene: training success rate" \
    --ylabel "success rate" "${curves[@]}"
  if [ ${#test_curves[@]} -gt 0 ]; then
    "$BUILD/learner/copo_plot" --out "$OUT/${scene}_test_success.png" --smooth 1 \
      --title "$scene: test success of snapshots ($EPISODES episodes each)" --ylabel "success rate" "${test_curves[@]}"
  fi
done

# Markdown: the evaluation (no rule-based vehicles), the generalisation table, the figures.
{
  echo "# Results"
  echo
  echo "Made by \`deploy/campaign/report.sh --runs $RUNS\` on $(date -u +%F). Evaluation: $EPISODES episodes per"
  echo "checkpoint, stochastic actions, LCF drawn from the learned distribution; mean over seeds of the"
  echo "per-episode means. Training figures: mean and std over seeds, smoothed over 5 iterations."
  echo
  echo "## Test success / failures per episode"
  echo
  awk -F, -v fr=0 -v scene_order="$SCENES" 'NR > 1 && $3 == fr {
      k = $1 SUBSEP $2; s[k] += $6; f[k] += $12; n[k]++; st[k] += $4; algos[$1] = 1; scenes[$2] = 1 }
    END {
      ns = split(scene_order, order, " ")
      line = "| |"; sep = "|---|"
      for (i = 1; i <= ns; i++) if (order[i] in scenes) { line = line " " order[i] " |"; sep = sep "---|" }
      print line; print sep
      for (a in algos) {
        line = "| " a " |"
        for (i = 1; i <= ns; i++) if (order[i] in scenes) {
          k = a SUBSEP order[i]
          if (n[k]) line = line sprintf(" %.3f / %.1f (%d seed%s, %.0fk steps) |", s[k] / n[k], f[k] / n[k], n[k], n[k] > 1 ? "s" : "", st[k] / n[k] / 1000)
          else line = line " - |"
        }
        print line
      }
    }' "$EVAL"
  if [ -f "$PROTO" ]; then
    echo
    echo "## Test success under three protocols (runs with snapshots)"
    echo
    echo "Mean ± std over seeds of: (a) the final checkpoint; (b) the mean of the last three checkpoints;"
    echo "(c) the authors' selection, which the published figures used: the top 5 snapshots by training"
    echo "episode reward (mean of the 10 iterations up to each) plus the final, each evaluated with the"
    echo "final LCF, the best reported. $EPISODES episodes per checkpoint. Rows: \`$(basename "$PROTO")\`."
    echo
    echo "| scene | algorithm | seeds | (a) final | (b) last 3 | (c) authors' best | failures / episode (a) |"
    echo "|---|---|---|---|---|---|---|"
    awk -F, 'NR > 1 { k = $3 SUBSEP $2; keys[k] = 1; n[k, $4]++; s[k, $4] += $7; q[k, $4] += $7 * $7; f[k, $4] += $10 }
      function ms(k, p,   m, v) { if (!n[k, p]) return "-"; m = s[k, p] / n[k, p]; v = q[k, p] / n[k, p] - m * m
        return sprintf("%.3f ± %.3f", m, v > 0 ? sqrt(v) : 0) }
      END { for (k in keys) { split(k, p, SUBSEP)
        printf("| %s | %s | %d | %s | %s | %s | %.1f |\n", p[1], p[2], n[k, "final"], ms(k, "final"), ms(k, "last3"),
               ms(k, "authors"), n[k, "final"] ? f[k, "final"] / n[k, "final"] : 0) } }' "$PROTO" | sort
  fi
  echo
  echo "## Runs"
  echo
  echo "| run | env steps | wall-clock | training success (last 5 iterations) | training success, last 2 % of env steps | test success, last 3 snapshots |"
  echo "|---|---|---|---|---|---|"
  for key in $(printf '%s\n' "${!GROUP[@]}" | sort | tr ' ' ':'); do
    IFS=, read -ra dirs <<< "${GROUP["${key/:/ }"]}"
    for d in "${dirs[@]}"; do
      tc="$OUT/test_curves/$(basename "$d").csv"
      snaps="-"
      [ -f "$tc" ] && snaps=$(tail -n +2 "$tc" | tail -n 3 | awk -F, '{ s += $2; n++; k = k (k ? ", " : "") int($1 / 1000) "k" }
        END { if (n) printf("%.3f (%s)", s / n, k); else printf("-") }')
      # Wall-clock over resumed segments: elapsed_s restarts with each process.
      awk -F, -v name="$(basename "$d")" -v snaps="$snaps" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "elapsed_s") e = i; next }
        { if ($e < prev) total += prev; prev = $e; steps = $2; s[NR] = $5; at[NR] = $2 }
        END { total += prev; m = 0; c = 0; for (i = NR; i > NR - 5 && i > 1; i--) { m += s[i]; c++ }
              # The authors plot the mean training success over 980 k-1 M env steps: the last 2 %.
              w = 0; wc = 0; for (i = NR; i > 1 && (wc == 0 || at[i] > 0.98 * steps); i--) { w += s[i]; wc++ }
              printf("| %s | %d | %dh%02dm | %.3f | %.3f | %s |\n", name, steps, total / 3600, (total % 3600) / 60,
                     c ? m / c : 0, wc ? w / wc : 0, snaps) }' "$d/progress.csv"
    done
  done
  echo
  echo "## Generalisation: success with a share of rule-based (IDM) vehicles"
  echo
  awk -F, 'NR > 1 { k = $1 SUBSEP $3 SUBSEP $2; s[k] += $6; n[k]++; rows[$1 SUBSEP $3] = 1; scenes[$2] = 1 }
    END {
      ns = split(scene_order, order, " ")
      line = "| algorithm | IDM share |"; sep = "|---|---|"
      for (i = 1; i <= ns; i++) if (order[i] in scenes) { line = line " " order[i] " |"; sep = sep "---|" }
      print line; print sep
      for (r in rows) {
        split(r, p, SUBSEP)
        line = sprintf("| %s | %.0f %% |", p[1], 100 * p[2])
        for (i = 1; i <= ns; i++) if (order[i] in scenes) {
          k = p[1] SUBSEP p[2] SUBSEP order[i]
          line = line (n[k] ? sprintf(" %.3f |", s[k] / n[k]) : " - |")
        }
        print line
      }
    }' "$EVAL" | { read -r h; read -r s; echo "$h"; echo "$s"; sort; }
  echo
  echo "Every row: \`$(basename "$EVAL")\` (crash, out-of-road, max-step rates, reward, efficiency, safety)."
  for scene in $scenes; do
    echo
    echo "## $scene"
    echo
    echo "![training success]($(basename "$OUT")/${scene}_success.png)" | sed "s|$(basename "$OUT")/||"
    [ -f "$OUT/${scene}_test_success.png" ] && echo && echo "![test success of snapshots](${scene}_test_success.png)"
    [ -f "$OUT/${scene}_lcf.png" ] && echo && echo "![LCF](${scene}_lcf.png)"
    for f in "$OUT/${scene}"_*_trajectory.png; do
      [ -f "$f" ] && echo && echo "![trajectories]($(basename "$f"))"
    done
  done
} > "$OUT/README.md"
# The 1 M-step campaign's tables (issue 17) go first when its collected runs are beside the report.
if compgen -G "$OUT/campaign/*/protocols.csv" > /dev/null; then
  python3 "$ROOT/deploy/campaign/campaign_table.py" "$OUT/campaign" --readme "$OUT/README.md"
fi
echo "report: $OUT/README.md" >&2
