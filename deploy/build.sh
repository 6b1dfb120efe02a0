#!/usr/bin/env bash
# Installs dependencies (deploy/bootstrap.sh) and builds the project in Release into build/
# (or $COPO_BUILD_DIR). Extra arguments go to CMake's configure step.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
bash "$ROOT/deploy/bootstrap.sh"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
