#!/usr/bin/env bash
# Fuzzes the inputs an attacker or a broken file controls, with libFuzzer (clang) and
# AddressSanitizer + UndefinedBehaviorSanitizer, starting from the committed corpus
# tests/fuzz/corpus/<target>:
#   fragment    a DDS sample's bytes -> Fast CDR -> the learner's fragment gate and conversion
#   config      experiment config text (--config)
#   checkpoint  checkpoint bytes: the file framing, then a parsed payload into the trainer
# Usage: deploy/fuzz.sh [--seconds N] [--target fragment|config|checkpoint]
#   --seconds  per target (default 60); the test command runs 15 s each
# New coverage-increasing inputs go to build-fuzz/new/<target> (copy the good ones into the
# corpus); a crash leaves build-fuzz/crash-* and makes this script fail.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
BUILD="${COPO_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_EACH=60 TARGETS=(fragment config checkpoint)
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) SECONDS_EACH="${2:?--seconds needs a number}"; shift 2 ;;
    --target) TARGETS=("${2:?--target needs a name}"); shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ "$SECONDS_EACH" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --seconds '$SECONDS_EACH' is not a number" >&2; exit 2; }
for t in "${TARGETS[@]}"; do
  case "$t" in fragment|config|checkpoint) ;; *) echo "fuzz.sh: no target '$t'" >&2; exit 2 ;; esac
done
bash "$ROOT/deploy/bootstrap.sh"
command -v clang++ > /dev/null || { echo "fuzz.sh: clang++ is needed (apt-get install clang)" >&2; exit 1; }
CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOPO_FUZZ=ON \
  -DCOPO_SANITIZE=address,undefined > /dev/null
cmake --build "$BUILD" -j"$(nproc)" --target "${TARGETS[@]/#/copo_fuzz_}"
status=0
for t in "${TARGETS[@]}"; do
  mkdir -p "$BUILD/new/$t"
  echo "fuzz.sh: $t for ${SECONDS_EACH}s" >&2
  # Fast DDS and protobuf allocate at exit in ways LeakSanitizer reports; leaks are not the target.
  if ! (cd "$BUILD" && ASAN_OPTIONS=detect_leaks=0 "./tests/copo_fuzz_$t" -max_total_time="$SECONDS_EACH" \
        -rss_limit_mb=2048 -max_len=1048576 -print_final_stats=1 "new/$t" "$ROOT/tests/fuzz/corpus/$t" \
        > "$BUILD/fuzz_$t.log" 2>&1); then
    echo "fuzz.sh: $t FAILED (crash input and log in $BUILD; tail below)" >&2
    tail -40 "$BUILD/fuzz_$t.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$BUILD/fuzz_$t.log" | tail -2 >&2
  fi
done
exit "$status"
