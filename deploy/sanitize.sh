#!/usr/bin/env bash
# Builds with a sanitizer and runs the tests under it (not part of .ci/run: the instrumented
# build and run take longer than CI allows beside the normal build; run it before a release).
#   deploy/sanitize.sh asan   AddressSanitizer + UndefinedBehaviorSanitizer, every test but the
#                             long ones, in build-asan/
#   deploy/sanitize.sh tsan   ThreadSanitizer on the unit tests of our threads (DDS queues and
#                             listeners, heartbeats, sending credit), in build-tsan/
# Suppressions (deploy/sanitizers/*.supp) name only findings inside the Debian libraries.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
KIND="${1:-}"
case "$KIND" in
  asan|tsan) ;;
  *) echo "usage: deploy/sanitize.sh asan|tsan" >&2; exit 2 ;;
esac
bash "$ROOT/deploy/bootstrap.sh"
cd "$ROOT"
cmake --preset "$KIND" > /dev/null
if [ "$KIND" = tsan ]; then  # only what the tsan test preset runs
  cmake --build --preset tsan -j"$(nproc)" --target copo_dds_tests copo_learner_tests
else
  cmake --build --preset "$KIND" -j"$(nproc)"
fi
ctest --preset "$KIND" --output-on-failure
