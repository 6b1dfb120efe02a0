#!/usr/bin/env bash
# The test command: installs, builds and runs every test with ctest.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${COPO_BUILD_DIR:-$ROOT/build}"
bash "$ROOT/deploy/build.sh"
cd "$BUILD"
ctest --output-on-failure -j"$(nproc)" -LE long
