# Helpers of the distributed integration tests (sourced). Waiting is by polling a condition
# with a deadline, never by a fixed sleep.

# Columns of progress.csv by header name (csv_column, csv_last).
source "$(dirname "${BASH_SOURCE[0]}")/../deploy/csv.sh"

# wait_for SECONDS DESCRIPTION COMMAND...: polls COMMAND every 0.1 s until it succeeds.
wait_for() {
  local limit="$1" what="$2"
  shift 2
  local deadline=$((SECONDS + limit))
  until "$@"; do
    if [ "$SECONDS" -ge "$deadline" ]; then
      echo "FAIL: timed out after ${limit} s waiting for: $what"
      return 1
    fi
    sleep 0.1
  done
}

# rows_at_least FILE N: FILE has a header and at least N data rows.
rows_at_least() { [ -f "$1" ] && [ $(($(wc -l < "$1") - 1)) -ge "$2" ]; }

# Fast DDS files in /dev/shm (participants that were not deleted leave some).
shm_count() { ls /dev/shm 2>/dev/null | grep -c fastrtps || true; }
shm_files() { ls /dev/shm 2>/dev/null | grep '^fastrtps_' | sort || true; }

# shm_as_found BEFORE DOMAIN...: once every process of the test has ended, removes what the dead
# left (segments, and the ports of the test's domains, with $BUILD/tests/copo_shm_clean) and
# checks that /dev/shm holds no Fast DDS file that it did not hold before (BEFORE: a file with
# the output of shm_files at the start). Kills -9 leave files; a test must not leave them.
shm_as_found() {
  local before="$1" d left
  shift
  for d in "$@"; do "$BUILD/tests/copo_shm_clean" --domain "$d" > /dev/null || return 1; done
  left=$(comm -13 "$before" <(shm_files) | tr '\n' ' ')
  [ -z "$left" ] || { echo "FAIL: the test left these in /dev/shm: $left"; return 1; }
}

small_config() {
  cat > "$1" <<'CFG'
scene { name: "intersection" num_agents: 6 }
algorithm: "copo"
env_steps_per_batch: 200
num_envs: 2
fragment_length: 50
hidden: 32
max_env_steps: 100000
CFG
}

# actors_up LOG K...: the learner's log reports each of the actors K... up (heard from).
actors_up() {
  local log="$1"
  shift
  for k in "$@"; do grep -q "actor $k up" "$log" || return 1; done
}

# actors_trained LOG K...: the learner's log reports a fragment of each actor K... trained on.
actors_trained() {
  local log="$1"
  shift
  for k in "$@"; do grep -q "actor $k: first fragment trained on" "$log" || return 1; done
}

# train_with_all LOG CSV ROWS K...: waits until the learner has trained on a fragment of every
# actor K..., then for ROWS more iterations. (Waiting for the actors' heartbeats was not enough:
# an actor is up before it has its first policy, and a batch could fill without it.)
train_with_all() {
  local log="$1" csv="$2" rows="$3"
  shift 3
  wait_for 120 "actors $* up at the learner" actors_up "$log" "$@" || return 1
  wait_for 120 "a fragment of each of actors $* trained on" actors_trained "$log" "$@" || return 1
  local base=0
  [ -f "$csv" ] && base=$(($(wc -l < "$csv") - 1))
  wait_for 120 "$rows iterations after all actors were up" rows_at_least "$csv" $((base + rows))
}

# json_field FILE KEY: KEY of the last JSON line in FILE (copo_inject --probe prints one).
json_field() { python3 -c 'import json,sys; print([json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")][-1][sys.argv[2]])' "$1" "$2"; }
