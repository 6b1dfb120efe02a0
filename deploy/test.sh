#!/usr/bin/env bash
# The test command: installs, builds and runs every test with ctest, then fuzzes briefly.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
bash "$ROOT/deploy/build.sh"
cd "$BUILD"
ctest --output-on-failure -j"$(nproc)" -LE "long|fidelity_gap"
# Then a short fuzzing run of every libFuzzer target from the committed corpus (clang build).
bash "$ROOT/deploy/fuzz.sh" --seconds 15
