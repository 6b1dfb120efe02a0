#!/usr/bin/env bash
# One config schema through the tools: --set reaches copo_train, copo_learner and the actors (via
# deploy/train.sh's run config), copo_eval and copo_render, for top-level, scene and reward
# fields; the trained checkpoint records them; a bad key or value is refused naming the field.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; tail -30 "$TMP/out.log" 2>/dev/null; exit 1; }
export COPO_BUILD_DIR="$BUILD"
T="$BUILD/learner/copo_train"

# copo_train: every kind of field, written as the run config.
"$T" --config "$ROOT/deploy/configs/roundabout_copo.pbtxt" --steps 5000 --seed 4 --set lidar_rays=36 \
  --set reward.crash_penalty=2.5 --set scene.reward.success_reward=7 --set neighbourhood=acted \
  --set 'precision="fp32"' --set respawn=false --write-config "$TMP/w.pbtxt" > "$TMP/out.log" 2>&1 \
  || fail "copo_train --write-config failed"
for line in 'name: "roundabout"' 'lidar_rays: 36' 'crash_penalty: 2.5' 'success_reward: 7' \
            'neighbourhood: "acted"' 'precision: "fp32"' 'respawn: false' 'seed: 4' 'max_env_steps: 5000'; do
  grep -qF "$line" "$TMP/w.pbtxt" || { cat "$TMP/w.pbtxt"; fail "the written config lacks '$line'"; }
done
expect_error() {  # expect_error WORDS COMMAND...
  local words="$1"
  shift
  "$@" > "$TMP/bad.log" 2>&1 && fail "$* succeeded"
  grep -qF -- "$words" "$TMP/bad.log" || { cat "$TMP/bad.log"; fail "$*: message lacks '$words'"; }
}
expect_error "--set lidar_rang=3: lidar_rang: unknown setting (settable: preset, scene.name" "$T" --set lidar_rang=3 --write-config -
expect_error "--set respawn_rule=x: scene.respawn_rule: must be fill_in_order or one_random" "$T" --set respawn_rule=x --write-config -
expect_error "--steps 0: max_env_steps: must be positive" "$T" --steps 0 --write-config -

# deploy/train.sh (learner and actors read the run config): the issue's command, short.
DOMAIN=$((40 + $$ % 20))
timeout 150 bash "$ROOT/deploy/train.sh" --steps 2048 --set num_agents=6 --set lidar_range=30 \
  --set reward.success_reward=5 --set hidden=32 --run-dir "$TMP/run" --domain "$DOMAIN" > "$TMP/out.log" 2>&1 \
  || fail "train.sh with --set failed"
rows_at_least "$TMP/run/progress.csv" 1 || fail "no progress rows"
"$BUILD/learner/copo_export" --show-config "$TMP/run/checkpoint.bin" > "$TMP/trained.pbtxt" || fail "--show-config failed"
for line in 'num_agents: 6' 'lidar_range: 30' 'success_reward: 5' 'hidden: 32'; do
  grep -qF "$line" "$TMP/trained.pbtxt" || { cat "$TMP/trained.pbtxt"; fail "the checkpoint's config lacks '$line'"; }
done
expect_error "scene.lidar_range: must be in (0, 500] metres" bash "$ROOT/deploy/train.sh" --steps 10 --set lidar_range=-5 --run-dir "$TMP/bad"
[ ! -f "$TMP/bad/checkpoint.bin" ] || fail "a refused config trained"

# copo_eval: settings for the evaluation, on a checkpoint and on its export alike.
"$BUILD/learner/copo_export" --checkpoint "$TMP/run/checkpoint.bin" --out "$TMP/policy.bin" > /dev/null || fail "copo_export failed"
for f in "$TMP/run/checkpoint.bin" "$TMP/policy.bin"; do
  "$BUILD/learner/copo_eval" --checkpoint "$f" --episodes 1 --set num_agents=3 --set horizon=150 \
    --json "$TMP/e.json" > "$TMP/out.log" 2>&1 || fail "copo_eval --set on $f failed"
  sed -n 's/.*success \([0-9.]*\)±.*/\1/p' "$TMP/out.log" >> "$TMP/successes"
done
[ "$(sort -u "$TMP/successes" | wc -l)" -eq 1 ] || fail "checkpoint and export evaluate differently: $(cat "$TMP/successes")"
expect_error "--set num_agent=3: num_agent: unknown setting" "$BUILD/learner/copo_eval" --checkpoint "$TMP/policy.bin" --set num_agent=3

# copo_render: the scene section's keys.
"$BUILD/learner/copo_render" --set lidar_range=30 --set reward.success_reward=5 --steps 2 --out "$TMP/f.png" > /dev/null 2>&1 \
  || fail "copo_render --set failed"
expect_error "scene.lidar_rays: expected a whole number, got 'many'" "$BUILD/learner/copo_render" --set lidar_rays=many --steps 1 --out "$TMP/g.png"
# copo_render with the trained population, from the checkpoint and from its export alike: the same
# episode (the policy's scene, its config with --set applied), so the same picture.
for f in "$TMP/run/checkpoint.bin" "$TMP/policy.bin"; do
  "$BUILD/learner/copo_render" --checkpoint "$f" --set num_agents=3 --steps 30 --seed 2 \
    --out "$TMP/trained_$(basename "$f").png" > "$TMP/out.log" 2>&1 || fail "copo_render --checkpoint $f failed"
  grep -q "at step 30, " "$TMP/out.log" || fail "copo_render --checkpoint $f did not step 30 times"
done
cmp -s "$TMP/trained_checkpoint.bin.png" "$TMP/trained_policy.bin.png" || fail "checkpoint and export render differently"
expect_error "trained on intersection, not on roundabout" "$BUILD/learner/copo_render" --checkpoint "$TMP/policy.bin" --scene roundabout --steps 1 --out "$TMP/g.png"
expect_error "--policy excludes --checkpoint" "$BUILD/learner/copo_render" --checkpoint "$TMP/policy.bin" --policy idm --steps 1 --out "$TMP/g.png"
echo "config CLI test passed"
