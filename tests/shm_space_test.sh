#!/usr/bin/env bash
# Shared memory that fits its machine, each case in a private mount namespace with its own
# tmpfs at /dev/shm (as a container has):
#  1. /dev/shm at 64 MB, then 16 MB: deploy/train.sh completes and trains; the log names the
#     segment size chosen or the UDP fallback; no process dies (of SIGBUS or anything else).
#  2. kill -9 of a learner: the next process to start removes its segment and ports, and keeps
#     those of a live participant.
set -uo pipefail
ROOT="$1" BUILD="$2"
source "$ROOT/tests/dist_test_lib.sh"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; tail -20 "$TMP"/*.log 2>/dev/null; exit 1; }
command -v unshare > /dev/null || fail "unshare (util-linux) is missing"
unshare -m true 2> /dev/null || { echo "SKIP: no mount namespaces here (needs root)"; exit 77; }

for size in 64 16; do
  DOMAIN=$((60 + $$ % 20))
  unshare -m bash -c "mount -t tmpfs -o size=${size}m tmpfs /dev/shm && \
    COPO_BUILD_DIR='$BUILD' timeout 150 bash '$ROOT/deploy/train.sh' --steps 4096 \
      --set num_agents=6 --set hidden=32 --run-dir '$TMP/run$size' --domain $DOMAIN" \
    > "$TMP/train$size.log" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] || fail "train.sh with a ${size} MB /dev/shm ended with rc $rc"
  rows_at_least "$TMP/run$size/progress.csv" 2 || fail "no training with a ${size} MB /dev/shm"
  grep -qE "shared-memory segment [0-9]+ MB|shared memory off, UDP only" "$TMP/train$size.log" \
    || fail "the log of the ${size} MB run names neither the segment size nor the fallback"
  ! grep -qiE "bus error|signal|core dumped" "$TMP/train$size.log" || fail "a process died (${size} MB)"
  echo "/dev/shm ${size} MB: $(grep -oE "shared-memory segment [0-9]+ MB|shared memory off, UDP only" "$TMP/train$size.log" | sort | uniq -c | tr -s ' ' | paste -sd';')"
done

# 2. Stale files: a live learner B, a learner A killed with -9, then a third process C starts.
cat > "$TMP/stale.sh" <<INNER
set -u
mount -t tmpfs -o size=512m tmpfs /dev/shm
small_cfg="$TMP/small.pbtxt"
lrn() { "$BUILD/learner/copo_learner" --config "\$small_cfg" --run-dir "$TMP/\$1" --run-id "stale-\$1" --domain "\$2" > "$TMP/\$1.log" 2>&1 & echo \$!; }
B=\$(lrn b 81); sleep 3
ls /dev/shm | sort > "$TMP/files_b"
A=\$(lrn a 82); sleep 3
ls /dev/shm | sort > "$TMP/files_ab"
kill -9 \$A; wait \$A 2> /dev/null
sleep 11  # older than the cleanup's 10 s guard for starting processes
C=\$(lrn c 83); sleep 3
ls /dev/shm | sort > "$TMP/files_bc"
kill \$B \$C; wait
INNER
small_config "$TMP/small.pbtxt"
unshare -m bash "$TMP/stale.sh" > "$TMP/stale.log" 2>&1
comm -13 "$TMP/files_b" "$TMP/files_ab" | grep -E "^fastrtps_[0-9a-f]{16}$" > "$TMP/a_segments"
[ -s "$TMP/a_segments" ] || fail "learner A made no segment"
grep -E "^fastrtps_[0-9a-f]{16}$" "$TMP/files_b" > "$TMP/b_segments"
[ -s "$TMP/b_segments" ] || fail "learner B made no segment"
while read -r f; do
  ! grep -qx "$f" "$TMP/files_bc" || fail "the killed learner's segment $f is still there"
  ! grep -qx "${f}_el" "$TMP/files_bc" || fail "the killed learner's lock ${f}_el is still there"
done < "$TMP/a_segments"
while read -r f; do
  grep -qx "$f" "$TMP/files_bc" || fail "the live learner's segment $f was removed"
done < "$TMP/b_segments"
grep -q "removed the shared-memory files of dead processes: [1-9]" "$TMP/c.log" \
  || fail "the next start does not report the removal"
echo "stale segments: $(wc -l < "$TMP/a_segments") of the killed learner removed, $(wc -l < "$TMP/b_segments") of the live one kept"
echo "shm space test passed"
