#!/usr/bin/env bash
# deploy/campaign/campaign_bursts.py on a synthetic collected run: onsets only after --after, two onsets
# close together or within one burst merged into one burst, a burst's length and peak, the KL of
# the update before the onset, its lead-up (a jump or a climb), a burst still on at the end, the
# split by source of a run with ends_by_source.csv, and clear errors for a bad tree or flags.
set -uo pipefail
ROOT="${1:?source dir}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
bursts() { python3 "$ROOT/deploy/campaign/campaign_bursts.py" "$TMP/c" "$@"; }
# progress ROWS...: each row "OUT_OF_ROAD KL"; iteration i is at i * 1000 env steps.
progress() {
  local dir="$TMP/c/$1" i=0; shift
  mkdir -p "$dir" && printf 'protocol,success\nfinal,0.5\n' > "$dir/protocols.csv"
  echo "iteration,env_steps,out_of_road_rate,kl" > "$dir/progress.csv"
  for row in "$@"; do i=$((i + 1)); echo "$i,$((i * 1000)),${row% *},${row#* }" >> "$dir/progress.csv"; done
}
# Iterations 1-2 are before --after 2500 (a high rate there is no onset); onset at 4 after the
# update of row 3 (KL 0.02); 5 dips below 0.35 and 6 rises again: merged; back below 0.15 at 8.
progress tollgate_copo_s0 "0.9 0.01" "0.05 0.01" "0.05 0.02" "0.50 0.01" "0.20 0.01" "0.70 0.01" \
  "0.30 0.01" "0.10 0.01" "0.05 0.01" "0.05 0.01"
out="$(bursts --after 2500)" || fail "rc $?: $out"
echo "$out" | grep -qx '| tollgate_copo_s0 | 0.150 | 1 | 2 | 0.70 | 4 | 0.0200, 0.0100 |' || fail "the burst: $out"
echo "$out" | grep -qx -- '- 1 bursts (2 onsets) in 1 of 1 runs' || fail "summary: $out"
# Its lead-up over the usual 0.150 (row 1's 0.9 is before --after but still shown); row 3 is
# within 0.05 of the usual share, so the burst jumps.
echo "$out" | grep -q -- 'median over bursts): -3 +0.750, -2 -0.100, -1 -0.100, 0 +0.350; 1 of 1 bursts jump' \
  || fail "lead-up: $out"
echo "$out" | grep -q 'KL before the jumps: 0.0200$' || fail "KL before the jump: $out"
# With --merge 1 the two onsets are two bursts; the first ends at 5, the second at 8 (7's 0.30 is not below --back 0.3).
out="$(bursts --after 2500 --merge 1 --back 0.3)" || fail "rc $?: $out"
echo "$out" | grep -qx '| tollgate_copo_s0 | 0.150 | 2 | 2 | 0.50, 0.70 | 1, 2 | 0.0200, 0.0100 |' || fail "--merge 1: $out"
# Two onsets 5 iterations apart (more than --merge 3) with the share not back below 0.15 in
# between: one burst, from iteration 4 to 11.
progress roundabout_ipo_s0 "0.05 0.01" "0.05 0.01" "0.05 0.01" "0.50 0.01" "0.30 0.01" "0.20 0.01" \
  "0.20 0.01" "0.20 0.01" "0.60 0.01" "0.30 0.01" "0.10 0.01" "0.05 0.01"
out="$(bursts --after 2500)" || fail "rc $?: $out"
echo "$out" | grep -qx '| roundabout_ipo_s0 | 0.200 | 1 | 2 | 0.60 | 7 | 0.0100, 0.0100 |' || fail "an onset inside a burst: $out"
rm -r "$TMP/c/roundabout_ipo_s0"
# A burst still on at the end, in the run's last 2 %; a run without bursts is counted, not listed.
progress tollgate_ipo_s0 "0.05 0.01" "0.05 0.01" "0.05 0.01" "0.60 0.03"
out="$(bursts --after 2500)" || fail "rc $?: $out"
echo "$out" | grep -qx '| tollgate_ipo_s0 (one in the last 2 %) | 0.325 | 1 | 1 | 0.60 | on at the end | 0.0100 |' || fail "open burst: $out"
progress bottleneck_ipo_s0 "0.05 0.01" "0.05 0.01" "0.05 0.01"
out="$(bursts --after 2500)" || fail "rc $?: $out"
echo "$out" | grep -q 'in 2 of 3 runs' || fail "runs without bursts: $out"
echo "$out" | grep -q bottleneck_ipo_s0 && fail "a run without bursts is listed: $out"
# A burst that climbs: the iteration before the onset is 0.15 over the usual 0.15.
progress parking_lot_ipo_s0 "0.05 0.01" "0.05 0.01" "0.10 0.01" "0.20 0.01" "0.30 0.01" "0.40 0.01" \
  "0.05 0.01" "0.05 0.01"
out="$(bursts --after 2500)" || fail "rc $?: $out"
echo "$out" | grep -q '2 of 3 bursts jump .* the others climb; KL before the jumps: 0.0200, 0.0100$' \
  || fail "a climbing burst: $out"
# With ends_by_source.csv, the first onset split by source: parking_lot_ipo_s0's burst starts
# at iteration 6; there scene 0 is at 0.60 and scene 1 at 0.10, so one of two is above 0.15.
e="$TMP/c/parking_lot_ipo_s0/ends_by_source.csv"
echo "iteration,env_steps,source,agents_ended,success,crash,out_of_road,max_step" > "$e"
echo "6,6000,0,10,2,1,5,2" >> "$e"  # replaced by the repeat below (a resumed run)
echo "6,6000,1,10,8,1,1,0" >> "$e"
echo "6,6000,0,10,3,1,6,0" >> "$e"
out="$(bursts --after 2500)" || fail "rc $?: $out"
echo "$out" | grep -qx '| parking_lot_ipo_s0 | 6000 | 0: 0.60 (6/10), 1: 0.10 (1/10) | 1 of 2 |' || fail "by source: $out"
echo "$out" | grep -qx -- '- every source above 0.15 at the onset in 0 of 1 bursts' || fail "by-source summary: $out"
echo "iteration,source" > "$e"
out="$(bursts --after 2500 2>&1)" && fail "an ends_by_source.csv without its columns accepted"
echo "$out" | grep -q 'parking_lot_ipo_s0/ends_by_source.csv: unreadable' || fail "named ends error: $out"
rm "$e"
# Bad input: named errors, rc != 0.
out="$(bursts --onset 0.1 --back 0.2 2>&1)" && fail "--back above --onset accepted"
echo "$out" | grep -q -- '--back <= --onset' || fail "flag error: $out"
echo "env_steps,kl" > "$TMP/c/bottleneck_ipo_s0/progress.csv"
out="$(bursts 2>&1)" && fail "a progress.csv without out_of_road_rate accepted"
echo "$out" | grep -q 'bottleneck_ipo_s0/progress.csv: unreadable progress' || fail "named error: $out"
out="$(python3 "$ROOT/deploy/campaign/campaign_bursts.py" "$TMP/none" 2>&1)" && fail "an empty tree accepted"
echo "$out" | grep -q 'no collected runs' || fail "empty tree error: $out"
echo "campaign_bursts: all checks passed"
