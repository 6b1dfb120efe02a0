#!/usr/bin/env bash
# Campaign lanes (issue 17): deploy/campaign/campaign.sh started in the background once per lane, from a
# frozen copy of the binaries and of deploy/, so that rebuilding or editing the tree does not
# touch a run in flight. The lanes share the plan (sweep.sh locks each run) and outlive the shell.
# Usage: deploy/campaign/campaign_lanes.sh start|status|stop [--lanes N] [--out runs/campaign]
#          [--collect docs/results/campaign] [--freeze DIR] [--refreeze] [--until WHEN]
#   start      freeze (once: DIR is kept across starts unless --refreeze) and start N lanes
#              (default: one per core), each with nice 19; a lane already running is kept;
#              --until WHEN: the lanes start no run expected to end after WHEN (campaign.sh)
#   status     the lanes (pid, state, what each trains, how far, its rate and time left) and the
#              plan's tally (campaign.sh --status)
#   stop       SIGTERM to each lane's scripts, then to its copo_train, which ends its step, writes
#              its checkpoint and exits: the next start resumes every run where it stopped; waits
#              up to 60 s
#   --freeze   where the frozen copy and the lane logs and pids live (default: OUT/.frozen)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
CMD="${1:-}"
[ $# -gt 0 ] && shift
case "$CMD" in -h|--help) sed -n '2,15p' "$0"; exit 0 ;; esac
OUT="$ROOT/runs/campaign" COLLECT="$ROOT/docs/results/campaign" FREEZE="" LANES="$(nproc)" REFREEZE=0 UNTIL=""
while [ $# -gt 0 ]; do
  case "$1" in
    --lanes) LANES="${2:?--lanes needs a number}"; shift 2 ;;
    --out) OUT="${2:?--out needs a directory}"; shift 2 ;;
    --collect) COLLECT="${2:?--collect needs a directory}"; shift 2 ;;
    --freeze) FREEZE="${2:?--freeze needs a directory}"; shift 2 ;;
    --refreeze) REFREEZE=1; shift ;;
    --until)
      # Read once, here: a lane started later in the session keeps the same end.
      UNTIL="$(date -d "${2:?--until needs a time}" +%s 2> /dev/null)" \
        || { echo "campaign_lanes.sh: --until '$2' is not a time date -d reads" >&2; exit 2; }
      shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "campaign_lanes.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$LANES" =~ ^[1-9][0-9]*$ ]] || { echo "campaign_lanes.sh: --lanes '$LANES' is not a positive number" >&2; exit 2; }
mkdir -p "$OUT" "$COLLECT"
OUT="$(cd "$OUT" && pwd)" COLLECT="$(cd "$COLLECT" && pwd)"
FREEZE="${FREEZE:-$OUT/.frozen}"
TOOLS="copo_train copo_export copo_eval copo_plot"

# A lane is alive when its pid runs campaign.sh (a pid file from before a reboot may name another);
# lanes started before deploy/campaign/ existed run deploy/campaign.sh.
alive() { [ -f "$1" ] && ps -o args= -p "$(cat "$1")" 2> /dev/null | grep -Eq "deploy/(campaign/)?campaign\.sh"; }

freeze() {
  if [ -x "$FREEZE/build/learner/copo_train" ] && [ -f "$FREEZE/root/deploy/campaign/campaign.sh" ] && [ "$REFREEZE" -eq 0 ]; then
    echo "campaign_lanes.sh: using the frozen copy in $FREEZE (built $(cat "$FREEZE/frozen_at"))" >&2
    return
  fi
  for t in $TOOLS; do
    [ -x "$BUILD/learner/$t" ] || { echo "campaign_lanes.sh: $BUILD/learner/$t is missing: run deploy/build.sh" >&2; exit 2; }
  done
  # Staged and renamed, so that a failed copy leaves the old freeze whole.
  local stage="$FREEZE.staged.$$"
  rm -rf "$stage" && mkdir -p "$stage/build/learner" "$stage/root"
  for t in $TOOLS; do cp "$BUILD/learner/$t" "$stage/build/learner/"; done
  cp "$BUILD/CMakeCache.txt" "$stage/build/" 2> /dev/null || true
  cp -r "$ROOT/deploy" "$stage/root/"
  echo "$(date -u +%FT%TZ) from $(git -C "$ROOT" rev-parse --short HEAD 2> /dev/null || echo '?')" > "$stage/frozen_at"
  # For hardware.txt (collect_run.sh): the commit, marked when the tree had uncommitted changes.
  echo "$(git -C "$ROOT" rev-parse --short HEAD 2> /dev/null || echo unknown)$(git -C "$ROOT" diff --quiet HEAD 2> /dev/null || echo '-dirty')" > "$stage/build/build_commit"
  if [ -d "$FREEZE" ]; then  # a refreeze keeps the lanes' logs
    cp "$FREEZE"/lane*.log "$stage/" 2> /dev/null || true
    rm -rf "$FREEZE"
  fi
  mv "$stage" "$FREEZE"
  echo "campaign_lanes.sh: froze $BUILD and deploy/ into $FREEZE" >&2
}

case "$CMD" in
  start)
    # A copy frozen before deploy/campaign/ existed (its campaign.sh in deploy/) is frozen again.
    [ -d "$FREEZE/root/deploy" ] && [ ! -f "$FREEZE/root/deploy/campaign/campaign.sh" ] && REFREEZE=1
    for f in "$FREEZE"/lane*.pid; do
      if [ "$REFREEZE" -eq 1 ] && alive "$f"; then
        echo "campaign_lanes.sh: $(basename "$f" .pid) is running: stop the lanes before --refreeze" >&2
        exit 2
      fi
    done
    freeze
    for k in $(seq 1 "$LANES"); do
      if alive "$FREEZE/lane$k.pid"; then
        echo "lane $k: already running (pid $(cat "$FREEZE/lane$k.pid"))"
        continue
      fi
      # setsid: a process group of its own (stop signals it whole) that outlives this shell.
      COPO_BUILD_DIR="$FREEZE/build" setsid nohup nice -n 19 bash "$FREEZE/root/deploy/campaign/campaign.sh" \
        --out "$OUT" --collect "$COLLECT" ${UNTIL:+--until "@$UNTIL"} >> "$FREEZE/lane$k.log" 2>&1 < /dev/null &
      pid=$!
      echo "$pid" > "$FREEZE/lane$k.pid"
      # The lane's share of the CPU against other sessions (Linux autogroups): only once it leads
      # its own session, or the write would lower the autogroup of this shell instead.
      for _ in $(seq 1 50); do
        [ "$(ps -o sid= -p "$pid" 2> /dev/null | tr -d ' ')" = "$pid" ] && break
        sleep 0.1
      done
      [ "$(ps -o sid= -p "$pid" 2> /dev/null | tr -d ' ')" = "$pid" ] && echo 19 > "/proc/$pid/autogroup" 2> /dev/null || true
      echo "lane $k: started (pid $pid, log $FREEZE/lane$k.log)${UNTIL:+, no run past $(date -d "@$UNTIL" +%H:%M)}"
      sleep 2  # the lanes take the plan's runs one after the other
    done
    ;;
  status)
    any=0
    for f in "$FREEZE"/lane*.pid; do
      [ -f "$f" ] || continue
      any=1 k="$(basename "$f" .pid)"
      if alive "$f"; then
        cmd="$(pgrep -g "$(cat "$f")" -a copo_train 2> /dev/null | head -1 || true)"
        run="$(grep -o -- '--run-dir [^ ]*' <<< "$cmd" | cut -d' ' -f2 || true)"
        steps="$(grep -o -- '--steps [0-9]*' <<< "$cmd" | cut -d' ' -f2 || true)"
        # How far the run is, at the mean rate of its last 10 iterations.
        progress=""
        if [ -n "$run" ] && [ -n "$steps" ] && [ -f "$run/progress.csv" ]; then
          progress="$(awk -F, -v total="$steps" 'NR == 1 { for (i = 1; i <= NF; i++) {
                if ($i == "env_steps") e = i; if ($i == "env_steps_per_s") r = i }; next }
              e && r { env = $e; rate[NR % 10] = $r; n++ }
              END { if (!n) exit; s = 0; m = 0; for (k in rate) { s += rate[k]; m++ }; s /= m
                printf ", %d of %d env steps, %.0f env steps/s", env, total, s
                if (s > 0) printf ", about %.0f min left", (total - env) / s / 60 }' "$run/progress.csv")"
        fi
        echo "$k: running (pid $(cat "$f"))${run:+, training $(basename "$run")}$progress"
      else
        echo "$k: not running"
      fi
    done
    [ "$any" -eq 1 ] || echo "no lanes started from $FREEZE"
    bash "$ROOT/deploy/campaign/campaign.sh" --out "$OUT" --collect "$COLLECT" --status | tail -1
    ;;
  stop)
    pids=()
    for f in "$FREEZE"/lane*.pid; do
      [ -f "$f" ] || continue
      if alive "$f"; then
        pg="$(cat "$f")"
        # The scripts first, so that none goes on to the next run; then copo_train, which ends
        # its step and writes its checkpoint while tee still carries its log (a dead tee would
        # end it with SIGPIPE before the checkpoint).
        for p in $(pgrep -g "$pg"); do
          case "$(ps -o comm= -p "$p" 2> /dev/null)" in
            copo_train | tee) ;;
            *) kill -TERM "$p" 2> /dev/null || true ;;
          esac
        done
        pkill -TERM -g "$pg" -x copo_train 2> /dev/null || true
        pids+=("$pg")
      fi
    done
    [ ${#pids[@]} -gt 0 ] || { echo "no lane running"; exit 0; }
    for _ in $(seq 1 60); do
      left=0
      for p in "${pids[@]}"; do pgrep -g "$p" > /dev/null && left=$((left + 1)); done
      [ "$left" -eq 0 ] && { echo "stopped ${#pids[@]} lane(s)"; exit 0; }
      sleep 1
    done
    echo "campaign_lanes.sh: $left lane(s) still running after 60 s" >&2
    exit 1
    ;;
  *)
    echo "usage: deploy/campaign/campaign_lanes.sh start|status|stop [options] (see --help)" >&2
    exit 2
    ;;
esac
