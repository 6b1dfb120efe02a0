#!/usr/bin/env bash
# deploy/campaign/campaign_estimate.py on synthetic collected runs: the median of the configuration's
# runs with their collection time, the fall-backs (algorithm, preset, every run), the share of
# steps left, and the earlier runs rescaled to the pace of the recent ones.
set -uo pipefail
ROOT="${1:?source dir}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# run NAME WALL_SECONDS COLLECT_SECONDS COLLECTED_AT: a collected run whose progress.csv took
# WALL_SECONDS in two segments (a resume restarts elapsed_s).
run() {
  mkdir -p "$TMP/c/$1"
  printf 'iteration,env_steps,elapsed_s\n1,1600,%s\n2,3200,%s\n3,4800,%s\n4,6400,%s\n' \
    "$(($2 / 4))" "$(($2 / 2))" "$(($2 / 4))" "$(($2 / 2))" > "$TMP/c/$1/progress.csv"
  printf 'protocol,success\nfinal,0.5\n' > "$TMP/c/$1/protocols.csv"
  printf 'cpu: test\ncollected: %s\ncollect_seconds: %s\n' "$4" "$3" > "$TMP/c/$1/hardware.txt"
}
old="2026-01-01T00:00:00Z" new="$(date -u +%FT%TZ)"
est() { python3 "$ROOT/deploy/campaign/campaign_estimate.py" --collect "$TMP/c" "$@"; }
run intersection_copo_s0 1000 0 "$old"
run intersection_copo_s1 3000 0 "$old"
run intersection_copo_s2 5000 0 "$old"
run roundabout_ipo_s0 400 100 "$old"
[ "$(est intersection_copo_s5)" = "3000 median of 3 intersection_copo runs" ] || fail "median: $(est intersection_copo_s5)"
[ "$(est --done 250000 intersection_copo_s5)" = "2250 median of 3 intersection_copo runs" ] || fail "steps left: $(est --done 250000 intersection_copo_s5)"
[ "$(est roundabout_ipo_s3 | cut -d' ' -f1)" = 500 ] || fail "collection time not counted: $(est roundabout_ipo_s3)"
[ "$(est tollgate_ipo_s0)" = "500 median of 1 ipo runs on any scene" ] || fail "algorithm fall-back: $(est tollgate_ipo_s0)"
[ "$(est intersection_ipo_authors_code_s0)" = "500 median of 1 ipo runs of any preset" ] || fail "preset fall-back: $(est intersection_ipo_authors_code_s0)"
[ "$(est tollgate_cl_s0)" = "2000 median of 4 all collected runs" ] || fail "every run: $(est tollgate_cl_s0)"
# A run collected now at half its configuration's earlier median: the earlier runs count at 0.5.
run intersection_copo_s3 1500 0 "$new"
[ "$(est roundabout_ipo_s3)" = "250 median of 1 roundabout_ipo runs, the earlier at 0.50 of their time (1 recent runs)" ] \
  || fail "pace: $(est roundabout_ipo_s3)"
[ "$(est intersection_copo_s5 | cut -d' ' -f1)" = 1500 ] || fail "pace with a recent run in the pool: $(est intersection_copo_s5)"
[ "$(est --recent-hours 0 roundabout_ipo_s3)" = "500 median of 1 roundabout_ipo runs" ] || fail "--recent-hours 0: $(est --recent-hours 0 roundabout_ipo_s3)"
# A collected run without a parseable progress.csv is left out; no runs, no estimate.
mkdir -p "$TMP/c/bottleneck_copo_s0" && echo "env_steps" > "$TMP/c/bottleneck_copo_s0/progress.csv" && touch "$TMP/c/bottleneck_copo_s0/protocols.csv"
[ "$(est bottleneck_copo_s1 | cut -d' ' -f2-)" = "median of 4 copo runs on any scene, the earlier at 0.50 of their time (1 recent runs)" ] \
  || fail "a broken run was counted: $(est bottleneck_copo_s1)"
[ "$(python3 "$ROOT/deploy/campaign/campaign_estimate.py" --collect "$TMP/none" x_s0)" = "unknown no collected run" ] || fail "no runs"
python3 "$ROOT/deploy/campaign/campaign_estimate.py" --collect "$TMP/c" nonsense > "$TMP/log" 2>&1 && fail "a bad name was accepted"
grep -q "run name 'nonsense' is not SCENE_ALGO_sSEED" "$TMP/log" || fail "bad name: $(cat "$TMP/log")"
echo "campaign estimate: PASS"
