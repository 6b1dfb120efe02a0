#!/usr/bin/env bash
# deploy/campaign/sweep.sh and deploy/campaign/report.sh end to end on a tiny grid: runs are trained, a finished
# run is skipped, an unfinished one resumes from its checkpoint, and the report gathers curves,
# the evaluation and generalisation tables, trajectory figures and the test success of the runs'
# snapshots into one README.md; collected runs give the campaign's tables and figures.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/deploy/csv.sh"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
export COPO_BUILD_DIR="$BUILD"
fail() { echo "FAIL: $*"; tail -20 "$TMP/log" 2>/dev/null; exit 1; }
sweep() { bash "$ROOT/deploy/campaign/sweep.sh" --scenes parking_lot --algos "copo ipo" --out "$TMP/sweep" --snapshot-every 1600 "$@" > "$TMP/log" 2>&1; }
sweep --steps 1600 || fail "sweep failed"
for r in parking_lot_copo_s0 parking_lot_ipo_s0; do
  [ -f "$TMP/sweep/$r/done" ] && [ -s "$TMP/sweep/$r/checkpoint.bin" ] || fail "$r not finished"
done
sweep --steps 1600 || fail "second sweep failed"
[ "$(grep -c "finished, skipped" "$TMP/log")" -eq 2 ] || fail "finished runs were not skipped"
# A longer budget for one run: it resumes (iterations continue) instead of starting over.
rm "$TMP/sweep/parking_lot_ipo_s0/done"
# ... but not while another sweep (a lane of the campaign) holds it: that one is passed by.
flock -o "$TMP/sweep/.locks/parking_lot_ipo_s0" sleep 60 &
holder=$!
sleep 0.5
bash "$ROOT/deploy/campaign/sweep.sh" --scenes parking_lot --algos ipo --steps 3200 --out "$TMP/sweep" > "$TMP/log" 2>&1 \
  || fail "sweep beside a held run failed"
pkill -P $holder sleep; kill $holder 2>/dev/null; wait $holder 2>/dev/null
grep -q "parking_lot_ipo_s0 is being trained by another sweep, skipped" "$TMP/log" || fail "a held run was not passed by"
[ "$(csv_last "$TMP/sweep/parking_lot_ipo_s0/progress.csv" iteration)" = 1 ] || fail "a held run was trained"
bash "$ROOT/deploy/campaign/sweep.sh" --scenes parking_lot --algos ipo --steps 3200 --out "$TMP/sweep" --snapshot-every 1600 > "$TMP/log" 2>&1 \
  || fail "resumed sweep failed"
iters=$(csv_column "$TMP/sweep/parking_lot_ipo_s0/progress.csv" iteration | tr '\n' ' ')
[ "$iters" = "1 2 " ] || fail "iterations after resume: '$iters'"
snaps=$(cd "$TMP/sweep/parking_lot_ipo_s0/snapshots" && ls | tr '\n' ' ')
[ "$snaps" = "checkpoint_000001600.bin checkpoint_000003200.bin " ] || fail "snapshots: '$snaps'"
bash "$ROOT/deploy/campaign/sweep.sh" --snapshot-every x > "$TMP/log" 2>&1 && fail "--snapshot-every x accepted"
grep -q "snapshot-every needs a whole number" "$TMP/log" || fail "bad --snapshot-every message"
bash "$ROOT/deploy/campaign/sweep.sh" --shard 2/2 > "$TMP/log" 2>&1 && fail "--shard 2/2 accepted"
grep -q "K must be below N" "$TMP/log" || fail "bad --shard message"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/sweep" --out "$TMP/report" --episodes 1 --fractions 0,0.5 \
  > "$TMP/log" 2>&1 || fail "report failed"
for f in README.md evaluation.csv parking_lot_success.png parking_lot_lcf.png \
         parking_lot_copo_trajectory.png parking_lot_ipo_trajectory.png parking_lot_test_success.png \
         test_curves/parking_lot_ipo_s0.csv; do
  [ -s "$TMP/report/$f" ] || fail "report lacks $f"
done
grep -q "| CoPO | 50 % |" "$TMP/report/README.md" || fail "no generalisation row in the report"
grep -q "parking_lot_ipo_s0 | 3200 |" "$TMP/report/README.md" || fail "no run row in the report"
# Training success over the last 2 % of env steps (the authors' window): here only iteration 2.
last=$(csv_last "$TMP/sweep/parking_lot_ipo_s0/progress.csv" success_rate | awk '{ printf("%.3f", $1) }')
grep -Eq "parking_lot_ipo_s0 \| 3200 \| [0-9]+h[0-9]{2}m \| [0-9.]+ \| $last \|" "$TMP/report/README.md" \
  || fail "training success of the last 2 % is not iteration 2's $last: $(grep parking_lot_ipo_s0 "$TMP/report/README.md")"
[ "$(csv_column "$TMP/report/test_curves/parking_lot_ipo_s0.csv" env_steps | tr '\n' ' ')" = "1600 3200 " ] \
  || fail "test curve rows: $(cat "$TMP/report/test_curves/parking_lot_ipo_s0.csv")"
grep -Eq "parking_lot_ipo_s0 \| 3200 \| .* \| [0-9.]+ \(1k, 3k\) \|" "$TMP/report/README.md" \
  || fail "no test success of the last snapshots in the run row"
# The three test protocols, side by side, for the run with snapshots: the authors' selection is
# the 2 snapshots (fewer than 5) plus the final, and the final protocol is the final checkpoint.
grep -Eq "^\| parking_lot \| IPO \| 1 \| [0-9.]+ ± [0-9.]+ \| [0-9.]+ ± [0-9.]+ \| [0-9.]+ ± [0-9.]+ \|" "$TMP/report/README.md" \
  || fail "no protocol row: $(grep -A4 'three protocols' "$TMP/report/README.md")"
grep -q "parking_lot_ipo_s0,IPO,parking_lot,authors,1600;3200,1," "$TMP/report/protocols.csv" \
  || fail "authors' selection: $(cat "$TMP/report/protocols.csv")"
grep -q "parking_lot_ipo_s0,IPO,parking_lot,final,3200,1," "$TMP/report/protocols.csv" || fail "final protocol row"
# A second report keeps the evaluations of unchanged checkpoints and the test curves of unchanged
# snapshots, and redoes both for another episode count or a changed checkpoint.
cp "$TMP/report/test_curves/parking_lot_ipo_s0.csv" "$TMP/curve_before"
cp "$TMP/report/evaluation.csv" "$TMP/evaluation_before"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/sweep" --out "$TMP/report" --episodes 1 --fractions 0,0.5 \
  > "$TMP/log" 2>&1 || fail "second report failed"
[ "$(grep -c "test curve of an earlier report kept" "$TMP/log")" -eq 2 ] || fail "test curves not kept"
cmp -s "$TMP/curve_before" "$TMP/report/test_curves/parking_lot_ipo_s0.csv" || fail "kept curve changed"
[ "$(grep -c "evaluation of an earlier report kept" "$TMP/log")" -eq 2 ] || fail "evaluations not kept"
[ "$(grep -c "test protocols of an earlier report kept" "$TMP/log")" -eq 2 ] || fail "protocols not kept: $(grep protocols "$TMP/log")"
cmp -s "$TMP/evaluation_before" "$TMP/report/evaluation.csv" || fail "kept evaluations changed"
# An evaluation kept from an older copo_eval (fewer columns) is made again: one header per table.
f="$TMP/report/evaluations/parking_lot_ipo_s0.csv"
cut -d, -f1-15,20 "$f" > "$f.old" && mv "$f.old" "$f"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/sweep" --out "$TMP/report" --episodes 1 --fractions 0,0.5 \
  > "$TMP/log" 2>&1 || fail "report beside an old evaluation failed"
[ "$(grep -c "evaluation of an earlier report kept" "$TMP/log")" -eq 1 ] || fail "an old-format evaluation was kept"
cmp -s "$TMP/evaluation_before" "$TMP/report/evaluation.csv" || fail "re-made evaluation differs"
# Kept rows name the checkpoint where it is now.
mv "$TMP/sweep" "$TMP/moved"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/moved" --out "$TMP/report" --episodes 1 --fractions 0,0.5 \
  > "$TMP/log" 2>&1 || fail "report of moved runs failed"
[ "$(grep -c "evaluation of an earlier report kept" "$TMP/log")" -eq 2 ] || fail "evaluations of moved runs not kept"
[ "$(grep -c "$TMP/moved/parking_lot_ipo_s0/checkpoint.bin" "$TMP/report/evaluation.csv")" -eq 2 ] \
  || fail "kept rows do not name the moved checkpoint: $(cat "$TMP/report/evaluation.csv")"
mv "$TMP/moved" "$TMP/sweep"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/sweep" --out "$TMP/report" --episodes 1 --fractions 0 \
  > "$TMP/log" 2>&1 || fail "report with other fractions failed"
grep -q "evaluation of an earlier report kept" "$TMP/log" && fail "evaluation kept for other fractions"
[ "$(grep -c ',parking_lot,0.5,' "$TMP/report/evaluation.csv")" -eq 0 ] || fail "rows of the old fractions left"
cp "$TMP/sweep/parking_lot_copo_s0/checkpoint.bin" "$TMP/sweep/parking_lot_ipo_s0/checkpoint.bin"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/sweep" --out "$TMP/report" --episodes 1 --fractions 0 \
  > "$TMP/log" 2>&1 || fail "report after a changed checkpoint failed"
grep -q "parking_lot_copo_s0: evaluation of an earlier report kept" "$TMP/log" || fail "unchanged run re-evaluated"
grep -q "parking_lot_ipo_s0: evaluation of an earlier report kept" "$TMP/log" && fail "changed checkpoint not re-evaluated"
# The IPO run started over with another seed: same snapshot names, other contents; its curve is
# redone.
rm -rf "$TMP/sweep/parking_lot_ipo_s0"
"$BUILD/learner/copo_train" --config "$ROOT/deploy/configs/parking_lot_ipo.pbtxt" --seed 1 --steps 3200 \
  --snapshot-every 1600 --run-dir "$TMP/sweep/parking_lot_ipo_s0" > "$TMP/log" 2>&1 || fail "retraining failed"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/sweep" --out "$TMP/report" --episodes 1 --fractions 0 \
  > "$TMP/log" 2>&1 || fail "report after retraining failed"
grep -q "parking_lot_copo_s0: test curve of an earlier report kept" "$TMP/log" || fail "unchanged curve redone"
grep -q "parking_lot_ipo_s0: test curve of an earlier report kept" "$TMP/log" && fail "curve of a retrained run kept"
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/sweep" --out "$TMP/report" --episodes 2 --fractions 0 \
  > "$TMP/log" 2>&1 || fail "third report failed"
grep -q "test curve of an earlier report kept" "$TMP/log" && fail "test curve kept for another episode count"
grep -q "evaluation of an earlier report kept" "$TMP/log" && fail "evaluation kept for another episode count"
# Results in git keep policy exports (copo_export), not checkpoints: run directories holding only
# exports give the same evaluations, and keep the cached ones (the cache key is the export's).
cp "$TMP/report/evaluation.csv" "$TMP/evaluation_ckpt"
for r in parking_lot_copo_s0 parking_lot_ipo_s0; do
  "$BUILD/learner/copo_export" --run-dir "$TMP/sweep/$r" > /dev/null || fail "copo_export --run-dir $r failed"
  mkdir -p "$TMP/light/$r/snapshots"
  cp "$TMP/sweep/$r/progress.csv" "$TMP/sweep/$r/policy.bin" "$TMP/light/$r/"
  cp "$TMP/sweep/$r/snapshots/"policy_*.bin "$TMP/light/$r/snapshots/"
done
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/light" --out "$TMP/report" --episodes 2 --fractions 0 \
  > "$TMP/log" 2>&1 || fail "report of exports failed"
for what in "evaluation" "test curve" "test protocols"; do
  [ "$(grep -c "$what of an earlier report kept" "$TMP/log")" -eq 2 ] || fail "$what not kept for the exports: $(cat "$TMP/log")"
done
bash "$ROOT/deploy/campaign/report.sh" --runs "$TMP/light" --out "$TMP/fresh" --episodes 2 --fractions 0 \
  > "$TMP/log" 2>&1 || fail "fresh report of exports failed"
cmp -s <(sed "s/,[^,]*$//" "$TMP/evaluation_ckpt") <(sed "s/,[^,]*$//" "$TMP/fresh/evaluation.csv") \
  || fail "exports evaluate differently from their checkpoints: $(diff "$TMP/evaluation_ckpt" "$TMP/fresh/evaluation.csv")"
cmp -s "$TMP/report/protocols.csv" "$TMP/fresh/protocols.csv" \
  || fail "protocols differ for exports: $(diff "$TMP/report/protocols.csv" "$TMP/fresh/protocols.csv")"
# A finished run collected for git: what the report needs, without the checkpoint.
bash "$ROOT/deploy/campaign/collect_run.sh" "$TMP/sweep/parking_lot_ipo_s0" "$TMP/collected" --episodes 1 > "$TMP/log" 2>&1 \
  || fail "collect_run.sh failed"
for f in progress.csv policy.bin protocols.csv evaluation.csv hardware.txt ends_by_source.csv; do
  [ -s "$TMP/collected/parking_lot_ipo_s0/$f" ] || fail "collected run lacks $f"
done
[ ! -e "$TMP/collected/parking_lot_ipo_s0/checkpoint.bin" ] || fail "the checkpoint was collected"
[ "$(csv_column "$TMP/collected/parking_lot_ipo_s0/protocols.csv" protocol | tr '\n' ' ')" = "final last3 authors " ] \
  || fail "collected protocols: $(cat "$TMP/collected/parking_lot_ipo_s0/protocols.csv")"
[ "$(csv_column "$TMP/collected/parking_lot_ipo_s0/evaluation.csv" idm_fraction | tr '\n' ' ')" = "0 0.25 0.5 0.75 " ] \
  || fail "collected evaluation: $(cat "$TMP/collected/parking_lot_ipo_s0/evaluation.csv")"
# The campaign's tables and figures from collected runs (deploy/campaign/campaign_table.py and
# deploy/campaign/campaign_figures.sh): one row per scene and algorithm, Figure 2 with both algorithms,
# the LCF figure for CoPO.
bash "$ROOT/deploy/campaign/collect_run.sh" "$TMP/sweep/parking_lot_copo_s0" "$TMP/collected" --episodes 1 > "$TMP/log" 2>&1 \
  || fail "collect_run.sh (copo) failed"
python3 "$ROOT/deploy/campaign/campaign_table.py" "$TMP/collected" > "$TMP/tables.md" || fail "campaign_table.py failed"
for a in copo ipo; do
  grep -q "^| parking_lot | $a | 1 | " "$TMP/tables.md" || fail "no Table 2 row for $a: $(cat "$TMP/tables.md")"
done
grep -q "^| parking_lot | paper | 1 / 1 | - | - | - |$" "$TMP/tables.md" \
  || fail "no CoPO-IPO row (one seed each: no t): $(cat "$TMP/tables.md")"
sed -n '/^## Driving style/,/^## Compute/p' "$TMP/tables.md" | grep -q "^| parking_lot | ipo | 1 | [0-9.]* ± 0.000 | " \
  || fail "no driving-style row: $(cat "$TMP/tables.md")"
# One row per run, with the LCF for CoPO only.
sed -n '/^## Per run/,/^## Compute/p' "$TMP/tables.md" | grep -q "^| parking_lot_copo_s0 | [0-9.]* | [0-9.]* | [0-9.]* | [0-9.]* | [0-9.]* | [0-9.]* | [0-9.]* | -\?[0-9.]* |$" \
  || fail "no per-run row for CoPO: $(cat "$TMP/tables.md")"
sed -n '/^## Per run/,/^## Compute/p' "$TMP/tables.md" | grep -q "^| parking_lot_ipo_s0 | .* | - |$" \
  || fail "no per-run row for IPO (no LCF): $(cat "$TMP/tables.md")"
# The bootstrap interval of CoPO - IPO: inside the range of resampled means, around the
# difference, the same on every call, and none for one seed.
python3 - "$ROOT/deploy/campaign/campaign_table.py" <<'PY' || fail "bootstrap interval"
import importlib.util, math, sys
spec = importlib.util.spec_from_file_location("campaign_table", sys.argv[1])
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)
a, b = [0.6, 0.7, 0.8, 0.9], [0.5, 0.5, 0.6, 0.4]
lo, hi = m.bootstrap_ci(a, b)
assert 0.0 <= lo < 0.25 < hi <= 0.5, (lo, hi)
assert (lo, hi) == m.bootstrap_ci(a, b)
assert all(math.isnan(x) for x in m.bootstrap_ci([0.5], b))
PY
# --readme puts the same tables into a results README before its first section, and replaces
# them there on the next run; a README with one marker only is refused and left as it was.
printf '# Results\n\nintro\n\n## Earlier runs\n\nkept\n' > "$TMP/README.md"
python3 "$ROOT/deploy/campaign/campaign_table.py" "$TMP/collected" --readme "$TMP/README.md" || fail "--readme failed"
cp "$TMP/README.md" "$TMP/README.first"
python3 "$ROOT/deploy/campaign/campaign_table.py" "$TMP/collected" --readme "$TMP/README.md" || fail "--readme (again) failed"
cmp -s "$TMP/README.md" "$TMP/README.first" || fail "--readme is not idempotent: $(diff "$TMP/README.first" "$TMP/README.md")"
grep -q "^### Table 2: " "$TMP/README.md" && grep -q "^| parking_lot | copo | 1 | " "$TMP/README.md" \
  || fail "--readme: no tables: $(cat "$TMP/README.md")"
order="$(grep -e '^intro$' -e '^## The 1 M-step campaign' -e '^## Earlier runs$' -e '^kept$' "$TMP/README.md" | tr '\n' '|')"
[ "$order" = "intro|## The 1 M-step campaign (issue 17)|## Earlier runs|kept|" ] \
  || fail "--readme: sections out of place: $(cat "$TMP/README.md")"
printf '# Results\n<!-- campaign tables: begin (deploy/campaign/campaign_table.py --readme) -->\n' > "$TMP/README.md"
cp "$TMP/README.md" "$TMP/README.first"
python3 "$ROOT/deploy/campaign/campaign_table.py" "$TMP/collected" --readme "$TMP/README.md" > "$TMP/log" 2>&1 \
  && fail "a README with one marker was accepted"
grep -q "only one of the campaign markers" "$TMP/log" || fail "--readme: no reason given: $(cat "$TMP/log")"
cmp -s "$TMP/README.md" "$TMP/README.first" || fail "--readme changed a refused README"
# Re-evaluating the collected runs changes nothing (the evaluation is deterministic); a changed
# figure in a committed evaluation is caught and left alone.
bash "$ROOT/deploy/campaign/campaign_reevaluate.sh" "$TMP/collected" --episodes 1 > "$TMP/log" 2>&1 || fail "re-evaluation failed: $(cat "$TMP/log")"
grep -q "0 updated, 2 already current, 0 differ" "$TMP/log" || fail "re-evaluation: $(cat "$TMP/log")"
cut -d, -f1-16 "$TMP/collected/parking_lot_ipo_s0/evaluation.csv" > "$TMP/old.csv"
cp "$TMP/old.csv" "$TMP/collected/parking_lot_ipo_s0/evaluation.csv"
bash "$ROOT/deploy/campaign/campaign_reevaluate.sh" "$TMP/collected" --episodes 1 > "$TMP/log" 2>&1 || fail "re-evaluation of old columns failed: $(cat "$TMP/log")"
grep -q "1 updated, 1 already current, 0 differ" "$TMP/log" || fail "re-evaluation of old columns: $(cat "$TMP/log")"
grep -q "speed_kmh_mean" "$TMP/collected/parking_lot_ipo_s0/evaluation.csv" || fail "re-evaluation did not add the columns"
sed 's/^\([^,]*,[^,]*,0,[^,]*,[^,]*,\)[^,]*/\10.123/' "$TMP/old.csv" > "$TMP/collected/parking_lot_ipo_s0/evaluation.csv"
bash "$ROOT/deploy/campaign/campaign_reevaluate.sh" "$TMP/collected" --episodes 1 > "$TMP/log" 2>&1 && fail "a changed evaluation was accepted"
grep -q "success_mean was 0.123" "$TMP/log" || fail "re-evaluation: no reason given: $(cat "$TMP/log")"
bash "$ROOT/deploy/campaign/campaign_figures.sh" "$TMP/collected" "$TMP/figs" > "$TMP/log" 2>&1 || fail "campaign_figures.sh failed"
grep -q "fig2_parking_lot.png (2 curves)" "$TMP/log" || fail "Figure 2 lacks a curve: $(cat "$TMP/log")"
[ -s "$TMP/figs/lcf_parking_lot.png" ] || fail "no LCF figure"
# The campaign's plan: every run listed with its state, read from the run and collected dirs.
mkdir -p "$TMP/camp/parking_lot_copo_s1" && cp "$TMP/sweep/parking_lot_ipo_s0/progress.csv" "$TMP/camp/parking_lot_copo_s1/"
cp -r "$TMP/collected/parking_lot_ipo_s0" "$TMP/collected/parking_lot_ipo_s1"
bash "$ROOT/deploy/campaign/campaign.sh" --out "$TMP/camp" --collect "$TMP/collected" --status > "$TMP/log" 2>&1 \
  || fail "campaign.sh --status failed"
grep -q "^parking_lot_ipo_s1 .* collected$" "$TMP/log" || fail "campaign: collected run not seen"
grep -q "^parking_lot_copo_s1 .* stopped at 3200 env steps$" "$TMP/log" || fail "campaign: stopped run not seen"
grep -q "^parking_lot_copo_s2 .* not started$" "$TMP/log" || fail "campaign: unstarted run not seen"
grep -q "^3 of [0-9]* runs collected" "$TMP/log" || fail "campaign: count wrong"
# A run's expected time from the runs collected here (tests/campaign_estimate_test.sh has the
# rules): their wall-clock and collection, scaled by the share of steps left.
grep -Eq "^collect_seconds: [0-9]+$" "$TMP/collected/parking_lot_ipo_s0/hardware.txt" || fail "no collect_seconds"
est() { python3 "$ROOT/deploy/campaign/campaign_estimate.py" --collect "$TMP/collected" "$@"; }
read -r whole basis < <(est --steps 3200 parking_lot_copo_s3)
[ "$basis" = "median of 1 parking_lot_copo runs" ] || fail "estimate basis: '$basis'"
read -r half _ < <(est --steps 3200 --done 1600 parking_lot_copo_s3)
[ "$whole" -gt 0 ] && [ $((whole / 2 - half)) -ge -1 ] && [ $((whole / 2 - half)) -le 1 ] \
  || fail "estimate of a half-done run: $half of $whole"
# --until: a lane starts no run expected to end after it (here: any, it is past).
bash "$ROOT/deploy/campaign/campaign.sh" --out "$TMP/camp" --collect "$TMP/collected" --until "-1 min" > "$TMP/log" 2>&1 \
  || fail "campaign.sh --until failed: $(tail -3 "$TMP/log")"
grep -q "^campaign: parking_lot_copo_s1 would take about [0-9]* min (median of 1 parking_lot_copo runs) and end after [0-9:]*: left for later$" "$TMP/log" \
  || fail "--until: no reason for a run left: $(head -3 "$TMP/log")"
grep -q "would end after" "$TMP/log" || fail "--until: no end message"
[ ! -d "$TMP/camp/intersection_copo_s5" ] && [ "$(csv_last "$TMP/camp/parking_lot_copo_s1/progress.csv" env_steps)" = 3200 ] \
  || fail "--until: a run was trained"
bash "$ROOT/deploy/campaign/campaign.sh" --until "half past never" > "$TMP/log" 2>&1 && fail "a bad --until was accepted"
grep -q "until 'half past never' is not a time" "$TMP/log" || fail "bad --until: no reason: $(cat "$TMP/log")"
bash "$ROOT/deploy/campaign/campaign.sh" --lanes 2 > "$TMP/log" 2>&1 && fail "campaign.sh accepted --lanes"
grep -q "unknown argument '--lanes'" "$TMP/log" || fail "campaign.sh: bad message for a bad argument"
echo "sweep and report test passed"
