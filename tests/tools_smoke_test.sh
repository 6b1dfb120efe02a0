#!/usr/bin/env bash
# Checks that the command-line tools work end to end: copo_render writes a real PNG, a trajectory
# plot and (when ffmpeg is installed) a video, bad input is refused with a message naming the
# field or flag, and copo_sim_bench prints its JSON fields.
set -euo pipefail
BIN="$1"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# The layering the link lines enforce (README "Layout"): the actor links no trainer, loss,
# optimiser or checkpoint code.
if command -v nm > /dev/null; then
  leaked=$(nm -C "$BIN/actor/copo_actor" | grep -E 'CopoTrainer|LocalTrainer|ppo_policy_loss|clipped_value_loss|lcf_meta_scale|NetworkBackend|checkpoint_file|parse_checkpoint|adam_update|Adam<|PolicyExport|FragmentGate|BatchAssembler' | head -3 || true)
  [ -z "$leaked" ] || fail "copo_actor links learner code: $leaked"
fi

"$BIN/learner/copo_render" --scene intersection --steps 20 --out "$TMP/f.png" --width 400
[ "$(head -c 8 "$TMP/f.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "not a PNG"
[ "$(stat -c %s "$TMP/f.png")" -gt 5000 ] || fail "PNG suspiciously small"

"$BIN/learner/copo_render" --scene roundabout --policy follow --steps 60 --trajectory \
  --window 25 --out "$TMP/t.png"
[ "$(head -c 8 "$TMP/t.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] ||
  fail "trajectory plot is not a PNG"
[ "$(stat -c %s "$TMP/t.png")" -gt 5000 ] || fail "trajectory PNG suspiciously small"
set +e
msg="$("$BIN/learner/copo_render" --trajectory --window 0 --out "$TMP/g.png" 2>&1)"; rc=$?
set -e
[ $rc -eq 2 ] || fail "--window 0 not refused with exit code 2 (rc $rc)"
echo "$msg" | grep -q -- "--window" || fail "error does not name --window: $msg"
set +e
msg="$("$BIN/learner/copo_render" --trajectory --steps 10 --out "$TMP/g.png" 2>&1)"; rc=$?
set -e
[ $rc -eq 2 ] || fail "--steps 10 with --window 25 not refused with exit code 2 (rc $rc)"
echo "$msg" | grep -q -- "--steps" || fail "error does not name --steps: $msg"

# A missing ffmpeg is reported as such (an empty PATH hides it whether installed or not).
set +e
msg="$(PATH=/nonexistent "$BIN/learner/copo_render" --steps 2 --video "$TMP/n.mp4" \
  --out "$TMP/g.png" 2>&1)"; rc=$?
set -e
[ $rc -eq 2 ] || fail "--video without ffmpeg not refused with exit code 2 (rc $rc)"
echo "$msg" | grep -q "ffmpeg" || fail "error does not name ffmpeg: $msg"
if command -v ffmpeg >/dev/null 2>&1; then
  "$BIN/learner/copo_render" --scene intersection --steps 30 --video "$TMP/v.mp4" \
    --width 400 --out "$TMP/v.png"
  [ -s "$TMP/v.mp4" ] || fail "video is missing or empty"
  [ "$(head -c 8 "$TMP/v.mp4" | tail -c 4)" = "ftyp" ] || fail "video is not an MP4"
else
  echo "ffmpeg not installed: --video check skipped"
fi

set +e
msg="$("$BIN/learner/copo_render" --scene highway --steps 1 --out "$TMP/g.png" 2>&1)"; rc=$?
set -e
[ $rc -ne 0 ] || fail "unknown scene accepted"
echo "$msg" | grep -q "unknown scene name 'highway'" || fail "unclear error: $msg"
set +e
msg="$("$BIN/learner/copo_render" --set num_agents=99 --steps 1 --out "$TMP/g.png" 2>&1)"; rc=$?
set -e
[ $rc -ne 0 ] || fail "num_agents=99 accepted"
echo "$msg" | grep -q "scene.num_agents" || fail "error does not name the field: $msg"
set +e
msg="$("$BIN/learner/copo_render" --steps 1 --out /nonexistent-dir/x.png 2>&1)"; rc=$?
set -e
[ $rc -ne 0 ] || fail "unwritable output accepted"
echo "$msg" | grep -q "/nonexistent-dir/x.png" || fail "error does not name the path: $msg"

json="$("$BIN/tests/bench/copo_sim_bench" --scene roundabout --agents 10 --steps 50 --json)"
for key in scene agents obs_dim env_steps_per_s agent_steps_per_s mean_alive_agents \
           bullet_only_env_steps_per_s; do
  echo "$json" | grep -q "\"$key\": " || fail "bench JSON lacks $key: $json"
done
echo "$json" | grep -q '"obs_dim": 91' || fail "obs_dim is not 91: $json"
# Evaluation and curves of a tiny trained run.
cat > "$TMP/tiny.pbtxt" <<'CFG'
scene { name: "intersection" num_agents: 6 horizon: 250 }
algorithm: "copo"
env_steps_per_batch: 100
hidden: 16
max_env_steps: 300
CFG
"$BIN/learner/copo_train" --config "$TMP/tiny.pbtxt" --run-dir "$TMP/run" > /dev/null 2>&1 || fail "copo_train failed"
"$BIN/learner/copo_eval" --checkpoint "$TMP/run/checkpoint.bin" --scene intersection --episodes 2 \
  --idm-fractions 0,0.5 --json "$TMP/e.json" --csv "$TMP/e.csv" --trajectory "$TMP/traj.png" --at 100 \
  --width 400 > "$TMP/eval.out" || fail "copo_eval failed"
for key in success crash out_of_road max_step reward efficiency safety failures; do
  grep -q "\"$key\": {\"mean\": " "$TMP/e.json" || fail "eval JSON lacks $key"
done
[ "$(wc -l < "$TMP/e.csv")" -eq 3 ] || fail "eval CSV: expected a header and 2 rows"
[ "$(head -c 8 "$TMP/traj.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "trajectory is not a PNG"
set +e
msg="$("$BIN/learner/copo_eval" --checkpoint "$TMP/run/checkpoint.bin" --scene roundabout 2>&1)"; rc=$?
set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "trained on intersection, not on roundabout" || fail "scene mismatch not refused: $msg"
head -c 200 "$TMP/run/checkpoint.bin" > "$TMP/torn.bin"
set +e
msg="$("$BIN/learner/copo_eval" --checkpoint "$TMP/torn.bin" 2>&1)"; rc=$?
set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "torn.bin" || fail "torn checkpoint not refused by name: $msg"
"$BIN/learner/copo_plot" --out "$TMP/curve.png" --smooth 1 "CoPO=$TMP/run" > /dev/null || fail "copo_plot failed"
[ "$(head -c 8 "$TMP/curve.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "curve is not a PNG"
set +e
msg="$("$BIN/learner/copo_plot" --out "$TMP/c2.png" "$TMP/run" 2>&1)"; rc=$?
set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "LABEL=RUN_DIR" || fail "bad curve spec not refused: $msg"
echo "tools smoke test passed"
