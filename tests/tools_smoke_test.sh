#!/usr/bin/env bash
# Checks that the command-line tools work end to end: copo_render writes a real PNG, bad input
# is refused with a message naming the field, and copo_sim_bench prints its JSON fields.
set -euo pipefail
BIN="$1"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$BIN/sim/render/copo_render" --scene intersection --steps 20 --out "$TMP/f.png" --width 400
[ "$(head -c 8 "$TMP/f.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "not a PNG"
[ "$(stat -c %s "$TMP/f.png")" -gt 5000 ] || fail "PNG suspiciously small"

set +e
msg="$("$BIN/sim/render/copo_render" --scene highway --steps 1 --out "$TMP/g.png" 2>&1)"; rc=$?
set -e
[ $rc -ne 0 ] || fail "unknown scene accepted"
echo "$msg" | grep -q "unknown scene name 'highway'" || fail "unclear error: $msg"
set +e
msg="$("$BIN/sim/render/copo_render" --set num_agents=99 --steps 1 --out "$TMP/g.png" 2>&1)"; rc=$?
set -e
[ $rc -ne 0 ] || fail "num_agents=99 accepted"
echo "$msg" | grep -q "scene.num_agents" || fail "error does not name the field: $msg"
set +e
msg="$("$BIN/sim/render/copo_render" --steps 1 --out /nonexistent-dir/x.png 2>&1)"; rc=$?
set -e
[ $rc -ne 0 ] || fail "unwritable output accepted"
echo "$msg" | grep -q "/nonexistent-dir/x.png" || fail "error does not name the path: $msg"

json="$("$BIN/tests/bench/copo_sim_bench" --scene roundabout --agents 10 --steps 50 --json)"
for key in scene agents obs_dim env_steps_per_s agent_steps_per_s mean_alive_agents \
           bullet_only_env_steps_per_s; do
  echo "$json" | grep -q "\"$key\": " || fail "bench JSON lacks $key: $json"
done
echo "$json" | grep -q '"obs_dim": 91' || fail "obs_dim is not 91: $json"
echo "tools smoke test passed"
